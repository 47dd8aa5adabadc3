#pragma once
/// fillOrdering: the fill-reducing order of a sparse Cholesky factorisation, by minimum degree
/// (amd_ordering.hpp) or by METIS's nested dissection.
///
/// On the Hessian of a whole paper pile both give about the same work. On its mirror-symmetric half
/// (energy/mirror_symmetry.hpp) AMD's order takes far more work than METIS's in large piles and a
/// little less in small ones, where METIS's own time, many times AMD's, does not pay.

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
