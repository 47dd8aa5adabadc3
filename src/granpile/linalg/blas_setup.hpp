#pragma once
/// The BLAS behind CHOLMOD's supernodal factorisation: its kernels and its threads.
///
/// Two of OpenBLAS's start-up choices are wrong for granpile, and its documented settings for
/// both (the variables OPENBLAS_CORETYPE and OPENBLAS_NUM_THREADS) are read only when the library
/// loads, before granpile's code runs:
///  - Debian 12's OpenBLAS 0.3.21 knows Intel CPUs by model number and gives those it does not
///    know, such as Emerald Rapids, its oldest x86-64 kernels (Prescott, SSE3; OpenBLAS issue
///    4267, fixed in 0.3.25), which factorise several times slower. Its exported
///    gotoblas_dynamic_quit / gotoblas_dynamic_init run its kernel selection again, and then it
///    reads OPENBLAS_CORETYPE.
///  - Its pthreads build starts a worker thread per core when it loads, and each spins on
///    sched_yield before it sleeps, on the cores granpile's own threads need. granpile keeps every
///    BLAS call on the calling thread (openblas_set_num_threads(1), public), so the workers never
///    get work; openblas_set_num_threads does not stop them, and its exported
///    blas_thread_shutdown_ does.
/// Both are looked up at run time, so that any other BLAS is left as it is.
/// tests/unit/linalg/sparse_cholesky_test.cpp checks each of them.

#include <string>

namespace granpile {

struct BlasSetup {
  std::string kernels;           ///< OpenBLAS's name for the kernels in use; empty: not OpenBLAS
  bool concurrentCalls = false;  ///< whether two threads may call it at once
};

/// On the first call only, before any BLAS call: where the BLAS is OpenBLAS, gives it the
/// kernels this CPU supports if it fell back to Prescott's (chooseBlasKernels), keeps every call
/// on the calling thread (granpile's threads run whole factorisations, and BLAS threads would make
/// results depend on their count), and stops its idle worker threads.
const BlasSetup& setUpBlas();

/// Where OpenBLAS runs Prescott's kernels, the user has not set OPENBLAS_CORETYPE, and this CPU
/// supports better ones: restarts it with those (restartBlasWith). Returns the kernels in use,
/// or empty where the BLAS is not OpenBLAS.
std::string chooseBlasKernels();

/// Restarts OpenBLAS's kernel selection as if OPENBLAS_CORETYPE were `coreType`; false where the
/// BLAS is not OpenBLAS.
bool restartBlasWith(const char* coreType);

}  // namespace granpile
