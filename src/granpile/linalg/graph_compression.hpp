#pragma once
/// The graph of a symmetric sparse pattern with each run of consecutive unknowns that have the
/// same neighbours merged into one vertex: a grain's two unknowns (x, z) in Newton's Hessian, or
/// one unknown for a grain on the axis of a mirror-symmetric half. Orderings on that graph
/// (amd_ordering.hpp, fill_ordering.hpp) cost a fraction of those on the unknowns and give the
/// same fill, since an elimination order never gains by splitting such a run.

#include <vector>

namespace granpile {

struct CompressedGraph {
  std::vector<int> first;   ///< vertex v's unknowns: first[v] .. first[v + 1] - 1
  std::vector<int> starts;  ///< the lower triangle of the vertices' pattern, compressed columns
  std::vector<int> rows;    ///< (no diagonal; each column's rows ascending)

  int vertices() const { return static_cast<int>(first.size()) - 1; }  ///< how many
  /// The order of the unknowns that eliminates each vertex's run where `vertexOrder` puts it.
  std::vector<int> expand(const std::vector<int>& vertexOrder) const;
};

/// The compressed graph of the n x n symmetric pattern given by compressed columns
/// (`columnStarts`, n + 1 of them, and `rows`: the lower triangle, each column's rows sorted).
CompressedGraph compress(int n, const int* columnStarts, const int* rows);

}  // namespace granpile
