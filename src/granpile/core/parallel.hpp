#pragma once
/// parallelFor and parallelMax: the one place granpile opens OpenMP loops.

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <limits>

namespace granpile {

/// Loops shorter than this run on one thread, outside any OpenMP region: below it, opening a
/// parallel region costs more than the loop.
/// Results never depend on it: every threaded loop in granpile is elementwise or ordered.
inline constexpr std::ptrdiff_t kMinParallelLoop = 8192;

/// Calls body(i) for i in [0, n), split statically over the threads when the loop is large:
/// when `work` (the elements the whole loop touches; by default n) exceeds kMinParallelLoop.
template <class Body>
inline void parallelFor(std::ptrdiff_t n, Body&& body, std::ptrdiff_t work = -1) {
  if ((work < 0 ? n : work) <= kMinParallelLoop) {
    for (std::ptrdiff_t i = 0; i < n; ++i) body(i);
    return;
  }
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) body(i);
}

/// The largest of valueOf(i) for i in [0, n) (-infinity when n = 0), threaded like parallelFor.
/// A maximum is exact, so the result does not depend on the thread count.
template <class ValueOf>
inline double parallelMax(std::ptrdiff_t n, ValueOf&& valueOf) {
  double largest = -std::numeric_limits<double>::infinity();
  if (n <= kMinParallelLoop) {
    for (std::ptrdiff_t i = 0; i < n; ++i) largest = std::max(largest, valueOf(i));
    return largest;
  }
#pragma omp parallel for schedule(static) reduction(max : largest)
  for (std::ptrdiff_t i = 0; i < n; ++i) largest = std::max(largest, valueOf(i));
  return largest;
}

/// Calls task(k) for k in [0, n), each on a thread of its own while there are threads (none
/// when `concurrent` is false): for a few large independent jobs. OpenMP regions inside a task
/// run on its thread alone.
template <class Task>
inline void parallelTasks(int n, Task&& task, bool concurrent = true) {
  const int threads = concurrent ? std::min(n, omp_get_max_threads()) : 1;
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(threads > 1 ? 1 : 0);
  if (threads > 1) {
#pragma omp parallel for num_threads(threads) schedule(static, 1)
    for (int k = 0; k < n; ++k) task(k);
  } else {
    for (int k = 0; k < n; ++k) task(k);
  }
  omp_set_max_active_levels(levels);
}

}  // namespace granpile
