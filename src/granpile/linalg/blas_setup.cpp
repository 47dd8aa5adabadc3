#include "granpile/linalg/blas_setup.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <string_view>

namespace granpile {
namespace {

// OpenBLAS up to 0.3.24 (Debian 12 ships 0.3.21) knows Intel CPUs by model number and gives
// those it does not know, such as Emerald Rapids (family 6, model 207), its Prescott kernels
// (OpenBLAS issue 4267, fixed in 0.3.25): there the supernodal factorisation of the L = 400
// Hessian took 1.7x as long as with the AVX-512 kernels (docs/performance.md). Its documented
// override is the variable OPENBLAS_CORETYPE, read when the library initialises; the exported
// gotoblas_dynamic_quit / gotoblas_dynamic_init run that initialisation again.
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

// OpenBLAS's functions are looked up at run time, so that any other BLAS is left as it is (the
// reference BLAS keeps no state, and two threads may call it at once).
BlasSetup setUp() {
  const auto coreName = lookUp<char*()>("openblas_get_corename");
  if (coreName == nullptr) return {"", true};
  const auto quit = lookUp<void()>("gotoblas_dynamic_quit");
  const auto init = lookUp<void()>("gotoblas_dynamic_init");
  const char* better = kernelsForThisCpu();
  // A user's own OPENBLAS_CORETYPE is kept.
  if (std::string_view(coreName()) == "Prescott" && std::getenv("OPENBLAS_CORETYPE") == nullptr &&
      quit != nullptr && init != nullptr && better != nullptr) {
    setenv("OPENBLAS_CORETYPE", better, 0);
    quit();
    init();
    unsetenv("OPENBLAS_CORETYPE");
  }
  if (const auto setThreads = lookUp<void(int)>("openblas_set_num_threads")) setThreads(1);
  // The pthreads build starts its worker threads when it is loaded, and each one spins on
  // sched_yield for about 0.13 s of CPU time before it sleeps (measured): a third of an L = 100
  // Newton run's samples, on the cores granpile's own threads need. With one thread per call
  // they never get work, so they are stopped.
  if (const auto stopWorkers = lookUp<void()>("blas_thread_shutdown_")) stopWorkers();
  // Debian's single-threaded OpenBLAS (openblas_get_parallel() = 0) races when two threads call
  // dsyrk or dtrsm at once (wrong results in about 1 call in 30, measured); its pthreads and
  // OpenMP builds lock.
  const auto parallel = lookUp<int()>("openblas_get_parallel");
  return {coreName(), parallel != nullptr && parallel() != 0};
}

}  // namespace

const BlasSetup& setUpBlas() {
  static const BlasSetup setup = setUp();
  return setup;
}

}  // namespace granpile
