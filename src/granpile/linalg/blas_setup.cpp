#include "granpile/linalg/blas_setup.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <string_view>

namespace granpile {
namespace {

// The best of OpenBLAS's x86-64 kernel sets that this CPU supports.
const char* kernelsForThisCpu() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl")) {
    return "SkylakeX";
  }
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return "Haswell";
  if (__builtin_cpu_supports("avx")) return "SandyBridge";
  return nullptr;
}

template <class Function>
Function* lookUp(const char* name) {
  return reinterpret_cast<Function*>(dlsym(RTLD_DEFAULT, name));
}

std::string coreName() {
  const auto name = lookUp<char*()>("openblas_get_corename");
  return name == nullptr ? std::string() : std::string(name());
}

BlasSetup setUp() {
  const std::string kernels = chooseBlasKernels();
  if (kernels.empty()) return {"", true};  // the reference BLAS keeps no state
  if (const auto setThreads = lookUp<void(int)>("openblas_set_num_threads")) setThreads(1);
  if (const auto stopWorkers = lookUp<void()>("blas_thread_shutdown_")) stopWorkers();
  // Debian's single-threaded OpenBLAS (openblas_get_parallel() = 0) races when two threads call
  // dsyrk or dtrsm at once (wrong results in about 1 call in 30); its pthreads and OpenMP builds
  // lock.
  const auto parallel = lookUp<int()>("openblas_get_parallel");
  return {kernels, parallel != nullptr && parallel() != 0};
}

}  // namespace

bool restartBlasWith(const char* coreType) {
  const auto quit = lookUp<void()>("gotoblas_dynamic_quit");
  const auto init = lookUp<void()>("gotoblas_dynamic_init");
  if (quit == nullptr || init == nullptr) return false;
  const char* saved = std::getenv("OPENBLAS_CORETYPE");
  const std::string before = saved == nullptr ? "" : saved;
  setenv("OPENBLAS_CORETYPE", coreType, 1);
  quit();
  init();
  if (saved == nullptr) {
    unsetenv("OPENBLAS_CORETYPE");
  } else {
    setenv("OPENBLAS_CORETYPE", before.c_str(), 1);
  }
  return true;
}

std::string chooseBlasKernels() {
  const std::string name = coreName();
  const char* better = kernelsForThisCpu();
  // A user's own OPENBLAS_CORETYPE is kept.
  if (name == "Prescott" && better != nullptr && std::getenv("OPENBLAS_CORETYPE") == nullptr) {
    restartBlasWith(better);
    return coreName();
  }
  return name;
}

const BlasSetup& setUpBlas() {
  static const BlasSetup setup = setUp();
  return setup;
}

}  // namespace granpile
