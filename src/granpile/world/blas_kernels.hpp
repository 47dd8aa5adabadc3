#pragma once
/// The BLAS kernels behind CHOLMOD's supernodal factorisation.

#include <string>

namespace granpile {

/// Makes a dynamic-architecture OpenBLAS run the kernels this CPU supports where its own
/// detection fell back to its oldest x86-64 ones (Prescott, SSE3) — the first call only, before
/// any BLAS call. Returns the kernels' name in use, empty where the BLAS is not OpenBLAS.
std::string selectBlasKernels();

}  // namespace granpile
