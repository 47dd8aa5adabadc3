#pragma once
/// amdOrdering: SuiteSparse's approximate minimum degree ordering of a symmetric sparse pattern,
/// on the graph of its 2x2 blocks where it has them.
///
/// Newton's Hessian couples each grain's two unknowns (x, z) to the same partners, so its pattern
/// is that of the grains' graph with every vertex doubled. AMD on the grains' graph, each grain's
/// two unknowns then kept together, gives the same fill (3.06e8 against 3.08e8 entries in L at
/// L = 3000), 2.7 times faster at L = 1000 and 11 times faster at L = 3000, where AMD on the
/// unknowns took 4.1 s (docs/performance.md).

#include <vector>

namespace granpile {

/// The fill-reducing order of the n x n symmetric pattern given by the compressed columns
/// (`columnStarts`, n + 1 of them, and `rows`: the lower triangle or the whole pattern, each
/// column's rows sorted):
/// element k is the unknown eliminated k-th. Unknowns 2g and 2g + 1 are ordered as one where the
/// pattern is made of 2x2 blocks, each unknown on its own otherwise. Throws std::bad_alloc when
/// AMD runs out of memory.
std::vector<int> amdOrdering(int n, const int* columnStarts, const int* rows);

}  // namespace granpile
