# Every dependency comes from a Debian package (scripts/install-deps); nothing is downloaded.
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
# granpile's parallel regions, and CHOLMOD's inside its supernodal factorisation, run on LLVM's
# OpenMP runtime (Debian's libomp-14-dev), which also serves the GOMP_* entry points that GCC and
# Debian's libcholmod call. GCC's libgomp ends every parallel region, even one that runs on a
# single thread, with a futex system call. CHOLMOD opens such regions for each of its larger
# supernodes; on a virtual machine whose system calls cost about a microsecond, an L = 1000 Newton
# run took 0.55 of its time without them (docs/performance.md). The runtime is linked before
# CHOLMOD, so that these symbols resolve to it; the libgomp that CHOLMOD still loads stays unused.
find_library(LLVM_OPENMP_LIBRARY omp PATHS /usr/lib/llvm-14/lib REQUIRED)
add_library(granpile_openmp INTERFACE)
target_compile_options(granpile_openmp INTERFACE ${OpenMP_CXX_FLAGS})
target_link_libraries(granpile_openmp INTERFACE ${LLVM_OPENMP_LIBRARY} Threads::Threads)
if(GRANPILE_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(GRANPILE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
# SuiteSparse's CHOLMOD, AMD and their common configuration (Debian's libsuitesparse-dev) ship
# neither CMake packages nor pkg-config files.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(component CHOLMOD AMD SuiteSparseConfig)
  string(TOLOWER ${component} name)  # libcholmod, libamd, libsuitesparseconfig
  find_library(${component}_LIBRARY ${name} REQUIRED)
  add_library(SuiteSparse::${component} UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::${component} PROPERTIES
                        IMPORTED_LOCATION "${${component}_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${SUITESPARSE_INCLUDE_DIR}")
endforeach()
# The BLAS and LAPACK behind CHOLMOD (Debian's alternatives: OpenBLAS), called directly for the
# separator's dense Schur complement (linalg/supernodal_halves.cpp).
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)
