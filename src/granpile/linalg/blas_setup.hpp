#pragma once
/// The BLAS behind CHOLMOD's supernodal factorisation: its kernels and its threads.

#include <string>

namespace granpile {

struct BlasSetup {
  std::string kernels;           ///< OpenBLAS's name for the kernels in use; empty: not OpenBLAS
  bool concurrentCalls = false;  ///< whether two threads may call it at once
};

/// On the first call only, before any BLAS call: where the BLAS is a dynamic-architecture
/// OpenBLAS, makes it run the kernels this CPU supports if its own detection fell back to its
/// oldest x86-64 ones (Prescott, SSE3), and keeps every call on the calling thread (granpile's
/// threads run whole factorisations, and BLAS threads would make results depend on their count),
/// and stops the idle worker threads it started when it was loaded.
const BlasSetup& setUpBlas();

}  // namespace granpile
