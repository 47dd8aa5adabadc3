// parallelMax: the exact maximum, whatever the thread count and the loop length. parallelTasks:
// each task once, on threads of their own where there are two, with OpenMP inactive inside. The
// OpenMP runtime behind granpile's regions and CHOLMOD's is LLVM's (cmake/Dependencies.cmake).

#include "granpile/core/parallel.hpp"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace granpile {
namespace {

TEST(ParallelMax, IsTheLargestValueOnOneAndTwoThreads) {
  for (const std::ptrdiff_t n :
       {std::ptrdiff_t{1}, std::ptrdiff_t{100}, 4 * kMinParallelLoop + 7}) {
    std::vector<double> values(static_cast<std::size_t>(n));
    for (std::ptrdiff_t i = 0; i < n; ++i) values[i] = std::sin(0.37 * static_cast<double>(i));
    values[static_cast<std::size_t>(n / 2)] = 3.0;  // one clear winner in the middle
    const int saved = omp_get_max_threads();
    for (const int threads : {1, 2}) {
      omp_set_num_threads(threads);
      EXPECT_EQ(parallelMax(n, [&](std::ptrdiff_t i) { return values[i]; }), 3.0) << n;
    }
    omp_set_num_threads(saved);
  }
}

TEST(ParallelMax, OfNothingIsMinusInfinity) {
  EXPECT_EQ(parallelMax(0, [](std::ptrdiff_t) { return 1.0; }),
            -std::numeric_limits<double>::infinity());
}

TEST(ParallelTasks, RunEachTaskOnceOnItsOwnThreadWithOpenMpInactiveInside) {
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    for (const bool concurrent : {false, true}) {
      std::vector<int> runs(2, 0), thread(2, -1), innerTeam(2, 0);
      parallelTasks(
          2,
          [&](int k) {
            ++runs[k];
            thread[k] = omp_get_thread_num();
#pragma omp parallel num_threads(2)
            {
#pragma omp single
              innerTeam[k] = omp_get_num_threads();
            }
          },
          concurrent);
      EXPECT_EQ(runs, std::vector<int>({1, 1}));
      EXPECT_EQ(innerTeam, std::vector<int>({1, 1})) << threads << concurrent;
      EXPECT_EQ(thread[1], threads == 2 && concurrent ? 1 : 0);
    }
  }
  omp_set_num_threads(saved);
}

// The entry points that GCC's code and Debian's libcholmod call (CHOLMOD: GOMP_parallel of version
// GOMP_4.0, omp_get_thread_num of OMP_1.0) resolve in the global scope, as the dynamic linker binds
// them. They must land in LLVM's runtime, not in the libgomp that libcholmod also loads.
TEST(OpenMpRuntime, ServesGranpileAndCholmodFromLlvmsLibomp) {
  for (const auto& [name, version] :
       {std::pair{"GOMP_parallel", "GOMP_4.0"}, std::pair{"omp_get_thread_num", "OMP_1.0"}}) {
    void* entry = dlvsym(RTLD_DEFAULT, name, version);
    ASSERT_NE(entry, nullptr) << name;
    Dl_info info{};
    ASSERT_NE(dladdr(entry, &info), 0) << name;
    EXPECT_NE(std::string(info.dli_fname).find("libomp.so"), std::string::npos)
        << name << " comes from " << info.dli_fname;
  }
}

}  // namespace
}  // namespace granpile
