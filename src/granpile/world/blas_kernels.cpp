#include "granpile/world/blas_kernels.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <string_view>

namespace granpile {
namespace {

// OpenBLAS up to 0.3.24 (Debian 12 ships 0.3.21) knows Intel CPUs by model number and gives
// those it does not know, such as Emerald Rapids (family 6, model 207), its Prescott kernels
// (OpenBLAS issue 4267, fixed in 0.3.25): there the supernodal factorisation of the L = 400
// Hessian took 1.5-2x as long as with the AVX-512 kernels (docs/performance.md). Its documented
// override is the variable OPENBLAS_CORETYPE, read when the library initialises; the exported
// gotoblas_dynamic_quit / gotoblas_dynamic_init run that initialisation again. They are looked up
// at run time, so that any other BLAS is left as it is.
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

std::string select() {
  using CoreName = char* (*)();
  using Hook = void (*)();
  const auto coreName = reinterpret_cast<CoreName>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  if (coreName == nullptr) return {};
  const auto quit = reinterpret_cast<Hook>(dlsym(RTLD_DEFAULT, "gotoblas_dynamic_quit"));
  const auto init = reinterpret_cast<Hook>(dlsym(RTLD_DEFAULT, "gotoblas_dynamic_init"));
  const char* better = kernelsForThisCpu();
  // A user's own OPENBLAS_CORETYPE is kept.
  if (std::string_view(coreName()) == "Prescott" && std::getenv("OPENBLAS_CORETYPE") == nullptr &&
      quit != nullptr && init != nullptr && better != nullptr) {
    setenv("OPENBLAS_CORETYPE", better, 0);
    quit();
    init();
    unsetenv("OPENBLAS_CORETYPE");
  }
  return coreName();
}

}  // namespace

std::string selectBlasKernels() {
  static const std::string name = select();
  return name;
}

}  // namespace granpile
