#pragma once
/// OMP_NUM_THREADS as the OpenMP runtime will read it: LLVM's runtime aborts on an empty value
/// or on more threads than it can make, and takes garbage from words.

#include <string>

namespace granpile {

/// The most threads per level that OMP_NUM_THREADS may ask for.
inline constexpr long kMaxThreadsPerLevel = 1024;

/// Call before the OpenMP runtime starts (the first OpenMP call or region). Where
/// OMP_NUM_THREADS is set but is not a comma-separated list of whole numbers from 1 to
/// kMaxThreadsPerLevel, it is removed, so that the runtime uses all cores; returns a line for
/// the user saying so, or empty where the variable is absent or valid.
std::string dropInvalidThreadCount();

}  // namespace granpile
