#include "granpile/linalg/fill_ordering.hpp"

#include <cholmod.h>

#include <new>
#include <stdexcept>
#include <string>

#include "granpile/linalg/amd_ordering.hpp"
#include "granpile/linalg/cholmod_view.hpp"
#include "granpile/linalg/graph_compression.hpp"

namespace granpile {
namespace {

std::vector<int> metisOnGraph(int n, const int* columnStarts, const int* rows) {
  std::vector<int> order(static_cast<std::size_t>(n));
  if (n == 0) return order;
  // CHOLMOD's matrix has no const members; cholmod_metis only reads it.
  cholmod_sparse a = lowerView(n, const_cast<int*>(columnStarts),  // NOLINT(*-const-cast)
                               const_cast<int*>(rows), nullptr);   // NOLINT(*-const-cast)
  cholmod_common c;
  cholmod_start(&c);
  c.print = 0;
  // Postordered along its elimination tree, so that a supernode's columns are neighbours.
  const int ok = cholmod_metis(&a, nullptr, 0, 1, order.data(), &c);
  const int status = c.status;
  cholmod_finish(&c);
  if (status == CHOLMOD_OUT_OF_MEMORY) throw std::bad_alloc();
  if (ok == 0) {
    throw std::runtime_error("METIS's ordering failed with status " + std::to_string(status));
  }
  return order;
}

std::vector<int> metisOrdering(int n, const int* columnStarts, const int* rows) {
  const CompressedGraph g = compress(n, columnStarts, rows);
  return g.expand(metisOnGraph(g.vertices(), g.starts.data(), g.rows.data()));
}

}  // namespace

std::vector<int> fillOrdering(FillOrdering kind, int n, const int* columnStarts, const int* rows) {
  return kind == FillOrdering::NestedDissection ? metisOrdering(n, columnStarts, rows)
                                                : amdOrdering(n, columnStarts, rows);
}

}  // namespace granpile
