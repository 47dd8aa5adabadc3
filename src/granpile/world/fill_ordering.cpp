#include "granpile/world/fill_ordering.hpp"

#include <cholmod.h>

#include <new>
#include <stdexcept>
#include <string>

#include "granpile/world/amd_ordering.hpp"

namespace granpile {
namespace {

std::vector<int> metisOrdering(int n, const int* columnStarts, const int* rows) {
  std::vector<int> order(static_cast<std::size_t>(n));
  if (n == 0) return order;
  cholmod_sparse a{};
  a.nrow = a.ncol = static_cast<std::size_t>(n);
  a.nzmax = static_cast<std::size_t>(columnStarts[n]);
  a.p = const_cast<int*>(columnStarts);  // NOLINT(cppcoreguidelines-pro-type-const-cast): read only
  a.i = const_cast<int*>(rows);          // NOLINT(cppcoreguidelines-pro-type-const-cast)
  a.stype = -1;
  a.itype = CHOLMOD_INT;
  a.xtype = CHOLMOD_PATTERN;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;
  cholmod_common c;
  cholmod_start(&c);
  c.print = 0;
  // Postordered along its elimination tree, so that a supernode's columns are neighbours.
  const int ok = cholmod_metis(&a, nullptr, 0, 1, order.data(), &c);
  const int status = c.status;
  cholmod_finish(&c);
  if (status == CHOLMOD_OUT_OF_MEMORY) throw std::bad_alloc();
  if (ok == 0)
    throw std::runtime_error("METIS's ordering failed with status " + std::to_string(status));
  return order;
}

}  // namespace

std::vector<int> fillOrdering(FillOrdering kind, int n, const int* columnStarts, const int* rows) {
  return kind == FillOrdering::NestedDissection ? metisOrdering(n, columnStarts, rows)
                                                : amdOrdering(n, columnStarts, rows);
}

}  // namespace granpile
