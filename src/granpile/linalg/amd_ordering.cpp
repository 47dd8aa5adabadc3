#include "granpile/linalg/amd_ordering.hpp"

#include <amd.h>

#include <cstddef>
#include <new>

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

// The pattern of the 2x2 blocks (grain g: unknowns 2g and 2g + 1) in `starts` and `grains`, and
// true, when every block is empty or full (a lower triangle's diagonal blocks: their own lower
// triangle).
bool blockPattern(int n, const int* columnStarts, const int* rows, std::vector<int>& starts,
                  std::vector<int>& grains) {
  if (n % 2 != 0) return false;
  starts.assign(static_cast<std::size_t>(n / 2) + 1, 0);
  grains.clear();
  for (int g = 0; g < n / 2; ++g) {
    const std::ptrdiff_t column = 2 * static_cast<std::ptrdiff_t>(g);
    const int* first = rows + columnStarts[column];
    const int* second = rows + columnStarts[column + 1];
    const int* end = rows + columnStarts[column + 2];
    // Sorted rows: a whole block lists rows 2h and 2h + 1 in both columns, except the diagonal
    // block of a triangle, which lists (2g, 2g), (2g + 1, 2g) and (2g + 1, 2g + 1) only.
    const int* a = first;
    const int* b = second;
    while (a != second || b != end) {
      if (a == second || b == end || *a % 2 != 0 || a + 1 == second || a[1] != *a + 1) {
        return false;
      }
      const int h = *a / 2;
      if (h == g && *b == 2 * g + 1) {  // the triangle's diagonal block: (2g + 1, 2g + 1) alone
        ++b;
      } else if (b + 1 < end && *b == 2 * h && b[1] == 2 * h + 1) {
        b += 2;
      } else {
        return false;
      }
      a += 2;
      grains.push_back(h);
    }
    starts[static_cast<std::size_t>(g) + 1] = static_cast<int>(grains.size());
  }
  return true;
}

}  // namespace

std::vector<int> amdOrdering(int n, const int* columnStarts, const int* rows) {
  std::vector<int> starts, grains;
  if (!blockPattern(n, columnStarts, rows, starts, grains)) return amd(n, columnStarts, rows);
  const std::vector<int> grainOrder = amd(n / 2, starts.data(), grains.data());
  std::vector<int> order(static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < grainOrder.size(); ++k) {
    order[2 * k] = 2 * grainOrder[k];
    order[2 * k + 1] = 2 * grainOrder[k] + 1;
  }
  return order;
}

}  // namespace granpile
