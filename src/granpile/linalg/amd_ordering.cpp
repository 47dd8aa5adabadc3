#include "granpile/linalg/amd_ordering.hpp"

#include <amd.h>

#include <cstddef>
#include <new>

#include "granpile/linalg/graph_compression.hpp"

namespace granpile {
namespace {

std::vector<int> amd(int n, const int* columnStarts, const int* rows) {
  std::vector<int> order(static_cast<std::size_t>(n));
  double control[AMD_CONTROL];
  amd_defaults(control);
  if (n > 0 &&
      amd_order(n, columnStarts, rows, order.data(), control, nullptr) == AMD_OUT_OF_MEMORY) {
    throw std::bad_alloc();
  }
  return order;
}

}  // namespace

std::vector<int> amdOrdering(int n, const int* columnStarts, const int* rows) {
  const CompressedGraph g = compress(n, columnStarts, rows);
  return g.expand(amd(g.vertices(), g.starts.data(), g.rows.data()));
}

}  // namespace granpile
