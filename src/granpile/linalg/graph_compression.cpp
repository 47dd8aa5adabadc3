#include "granpile/linalg/graph_compression.hpp"

#include <algorithm>
#include <cstddef>
#include <span>

namespace granpile {

CompressedGraph compress(int n, const int* columnStarts, const int* rows) {
  // Each unknown's neighbours, ascending: the columns before it that hold it, then its own rows.
  std::vector<int> degree(static_cast<std::size_t>(n) + 1, 0);
  for (int c = 0; c < n; ++c) {
    for (int k = columnStarts[c]; k < columnStarts[c + 1]; ++k) {
      if (rows[k] == c) continue;
      ++degree[static_cast<std::size_t>(c) + 1];
      ++degree[static_cast<std::size_t>(rows[k]) + 1];
    }
  }
  std::vector<int> adjacencyStart(degree);
  for (std::size_t v = 1; v < adjacencyStart.size(); ++v)
    adjacencyStart[v] += adjacencyStart[v - 1];
  std::vector<int> adjacency(static_cast<std::size_t>(adjacencyStart.back()));
  std::vector<int> next(adjacencyStart.begin(), adjacencyStart.end() - 1);
  for (int c = 0; c < n; ++c) {
    for (int k = columnStarts[c]; k < columnStarts[c + 1]; ++k) {
      if (rows[k] == c) continue;
      adjacency[static_cast<std::size_t>(next[static_cast<std::size_t>(c)]++)] = rows[k];
      adjacency[static_cast<std::size_t>(next[static_cast<std::size_t>(rows[k])]++)] = c;
    }
  }
  const auto neighbours = [&](int v) {
    return std::span<const int>(adjacency.data() + adjacencyStart[static_cast<std::size_t>(v)],
                                adjacency.data() + adjacencyStart[static_cast<std::size_t>(v) + 1]);
  };
  // v + 1 joins v's run when their neighbours, each with the other taken out, are the same.
  const auto sameNeighbours = [&](int v) {
    const std::span<const int> a = neighbours(v);
    const std::span<const int> b = neighbours(v + 1);
    if (a.size() != b.size() || std::find(a.begin(), a.end(), v + 1) == a.end()) return false;
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
      if (a[i] == v + 1) {
        ++i;
      } else if (b[j] == v) {
        ++j;
      } else if (a[i++] != b[j++]) {
        return false;
      }
    }
    return true;
  };
  CompressedGraph g;
  std::vector<int> vertexOf(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v) {
    if (v == 0 || !sameNeighbours(v - 1)) g.first.push_back(v);
    vertexOf[static_cast<std::size_t>(v)] = static_cast<int>(g.first.size()) - 1;
  }
  g.first.push_back(n);
  const int vertices = static_cast<int>(g.first.size()) - 1;
  g.starts.assign(static_cast<std::size_t>(vertices) + 1, 0);
  for (int w = 0; w < vertices; ++w) {
    // The lower triangle of vertex w's column: the vertices after it next to its first unknown.
    for (const int u : neighbours(g.first[static_cast<std::size_t>(w)])) {
      const int x = vertexOf[static_cast<std::size_t>(u)];
      if (x > w &&
          (g.rows.size() == static_cast<std::size_t>(g.starts[static_cast<std::size_t>(w)]) ||
           g.rows.back() != x)) {
        g.rows.push_back(x);
      }
    }
    g.starts[static_cast<std::size_t>(w) + 1] = static_cast<int>(g.rows.size());
  }
  return g;
}

std::vector<int> CompressedGraph::expand(const std::vector<int>& vertexOrder) const {
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(first.back()));
  for (const int w : vertexOrder) {
    for (int v = first[static_cast<std::size_t>(w)]; v < first[static_cast<std::size_t>(w) + 1];
         ++v) {
      order.push_back(v);
    }
  }
  return order;
}

}  // namespace granpile
