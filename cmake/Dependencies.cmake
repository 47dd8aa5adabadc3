# Every dependency comes from a Debian package (scripts/install-deps); nothing is downloaded.
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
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
# separator's dense Schur complement (world/supernodal_halves.cpp).
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)
