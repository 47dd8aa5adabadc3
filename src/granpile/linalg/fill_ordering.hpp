#pragma once
/// fillOrdering: the fill-reducing order of a sparse Cholesky factorisation, by minimum degree
/// (amd_ordering.hpp) or by METIS's nested dissection.
///
/// On the Hessian of a whole paper pile both give the same work (8.1e9 flops at L = 1000). On its
/// mirror-symmetric half (mirror_symmetry.hpp) AMD's order takes 2.5 times the work of METIS's at
/// L = 1000 (7.3e9 against 3.0e9 flops) and 1.8 times at L = 400, and 0.85 of it at L = 100; there
/// METIS takes about 0.45 s at L = 1000 against AMD's 30-60 ms (docs/performance.md).

#include <vector>

namespace granpile {

enum class FillOrdering {
  MinimumDegree,     ///< SuiteSparse's AMD
  NestedDissection,  ///< METIS's nested dissection, through CHOLMOD
};

/// The order of the n x n symmetric pattern given by compressed columns (`columnStarts`, n + 1
/// of them, and `rows`: the lower triangle, each column's rows sorted): element k is the unknown
/// eliminated k-th. Throws std::bad_alloc when the ordering runs out of memory.
std::vector<int> fillOrdering(FillOrdering kind, int n, const int* columnStarts, const int* rows);

}  // namespace granpile
