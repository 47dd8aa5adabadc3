// parallelMax: the exact maximum, whatever the thread count and the loop length. parallelTasks:
// each task once, on threads of their own where there are two, with OpenMP inactive inside. The
// OpenMP runtime behind granpile's regions and CHOLMOD's is LLVM's (cmake/Dependencies.cmake).

#include "granpile/core/parallel.hpp"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "granpile/core/thread_environment.hpp"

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

// One OpenMP runtime in the process: the libgomp.so.1 that libcholmod asks for is the build's
// empty alias (cmake/Dependencies.cmake), not GCC's runtime.
TEST(OpenMpRuntime, IsTheOnlyOneLoaded) {
  std::ifstream maps("/proc/self/maps");
  std::set<std::string> runtimes;
  for (std::string line; std::getline(maps, line);) {
    const auto slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    const std::string name = path.substr(path.rfind('/') + 1);
    if (name.rfind("libgomp", 0) == 0 || name.rfind("libomp", 0) == 0) runtimes.insert(path);
  }
  ASSERT_FALSE(runtimes.empty());
  long checked = 0;
  for (const std::string& path : runtimes) {
    ++checked;
    const bool llvm = path.find("libomp") != std::string::npos;
    const bool alias = path.find("/openmp/libgomp.so.1") != std::string::npos;
    EXPECT_TRUE(llvm || alias) << path << " is a second OpenMP runtime";
  }
  EXPECT_GE(checked, 2);  // LLVM's runtime and the alias
}

TEST(ThreadEnvironment, DropsWhatIsNotAThreadCount) {
  const char* saved = std::getenv("OMP_NUM_THREADS");
  const std::string before = saved ? saved : "";
  for (const char* bad : {"", "abc", "0", "-2", "99999999", "2,", "4,x", " 2"}) {
    setenv("OMP_NUM_THREADS", bad, 1);
    EXPECT_NE(dropInvalidThreadCount().find("OMP_NUM_THREADS"), std::string::npos) << bad;
    EXPECT_EQ(std::getenv("OMP_NUM_THREADS"), nullptr) << bad;
  }
  for (const char* good : {"1", "2", "1024", "4,2"}) {
    setenv("OMP_NUM_THREADS", good, 1);
    EXPECT_EQ(dropInvalidThreadCount(), "") << good;
    EXPECT_STREQ(std::getenv("OMP_NUM_THREADS"), good);
  }
  unsetenv("OMP_NUM_THREADS");
  EXPECT_EQ(dropInvalidThreadCount(), "");
  if (saved) setenv("OMP_NUM_THREADS", before.c_str(), 1);
}

}  // namespace
}  // namespace granpile
