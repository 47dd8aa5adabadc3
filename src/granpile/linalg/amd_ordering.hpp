#pragma once
/// amdOrdering: SuiteSparse's approximate minimum degree ordering of a symmetric sparse pattern,
/// on its compressed graph (graph_compression.hpp): Newton's Hessian couples each grain's two
/// unknowns to the same partners, and AMD on the grains' graph gives the fill of AMD on the
/// unknowns at a fraction of its time.

#include <vector>

namespace granpile {

/// The fill-reducing order of the n x n symmetric pattern given by the compressed columns
/// (`columnStarts`, n + 1 of them, and `rows`: the lower triangle, each column's rows sorted):
/// element k is the unknown eliminated k-th; the unknowns of a run with the same neighbours are
/// eliminated together. Throws std::bad_alloc when AMD runs out of memory.
std::vector<int> amdOrdering(int n, const int* columnStarts, const int* rows);

}  // namespace granpile
