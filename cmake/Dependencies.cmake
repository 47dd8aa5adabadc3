# Every dependency comes from a Debian package (scripts/install-deps); nothing is downloaded.
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
# The power diagram of the grains for analysis.volume = "voronoi" (analysis/radical_cells.hpp).
find_package(CGAL 5 REQUIRED)
find_package(Threads REQUIRED)
# One OpenMP runtime, LLVM's (Debian's libomp-14-dev), serves granpile's parallel regions and
# CHOLMOD's, through the GOMP_* entry points that GCC's code and Debian's libcholmod call. GCC's
# libgomp ends every parallel region, even one that runs on a single thread, with a futex system
# call, and CHOLMOD opens such regions for each of its larger supernodes: on a virtual machine,
# where a system call costs about a microsecond, that is a large part of a Newton run. No option
# of CHOLMOD or libgomp removes those regions or that call.
#
# libcholmod names libgomp.so.1 as a dependency, and would load GCC's runtime beside LLVM's: two
# runtimes that each parse OMP_NUM_THREADS (LLVM's aborts on an empty one) and keep their own
# threads. libcholmod's RUNPATH ($ORIGIN) keeps any RPATH of ours from redirecting its search,
# but the dynamic linker satisfies a dependency by name from the objects already loaded. So the
# programs load first a library named libgomp.so.1 that holds no code, only the symbol versions
# libcholmod asks for (cmake/gomp_alias/): every OpenMP symbol then binds to LLVM's runtime, the
# one OpenMP runtime in the process. tests/unit/core/parallel_test.cpp checks both.
find_library(LLVM_OPENMP_LIBRARY omp PATHS /usr/lib/llvm-14/lib REQUIRED)
add_library(granpile_gomp_alias SHARED ${PROJECT_SOURCE_DIR}/cmake/gomp_alias/gomp_alias.cpp)
set_target_properties(granpile_gomp_alias PROPERTIES
                      OUTPUT_NAME gomp SOVERSION 1
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/openmp
                      LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/gomp_alias/libgomp.map)
target_link_options(granpile_gomp_alias PRIVATE
                    "LINKER:--version-script=${PROJECT_SOURCE_DIR}/cmake/gomp_alias/libgomp.map")
# Linked even though no symbol of it is used (the toolchain links --as-needed).
set(CMAKE_LINK_LIBRARY_USING_no_as_needed
    "LINKER:--push-state,--no-as-needed" "<LINK_ITEM>" "LINKER:--pop-state")
set(CMAKE_LINK_LIBRARY_USING_no_as_needed_SUPPORTED TRUE)
add_library(granpile_openmp INTERFACE)
target_compile_options(granpile_openmp INTERFACE ${OpenMP_CXX_FLAGS})
target_link_libraries(granpile_openmp INTERFACE "$<LINK_LIBRARY:no_as_needed,granpile_gomp_alias>"
                      ${LLVM_OPENMP_LIBRARY} Threads::Threads)
if(GRANPILE_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
# The Python module, for Debian's /usr/bin/python3 (python3-dev, pybind11-dev, python3-numpy).
set(GRANPILE_PYTHON_FOUND OFF)
if(NOT GRANPILE_PYTHON STREQUAL "OFF")
  set(PYBIND11_FINDPYTHON ON)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
  if(GRANPILE_PYTHON STREQUAL "ON")
    find_package(pybind11 CONFIG REQUIRED)
  else()
    find_package(pybind11 CONFIG QUIET)
  endif()
  set(GRANPILE_PYTHON_FOUND ${pybind11_FOUND})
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
# OpenMPI (Debian's libopenmpi-dev) spreads an ensemble's realisations over the ranks of an
# mpirun launch (app/ranks.hpp): used where found unless GRANPILE_MPI is OFF; ON requires it.
set(GRANPILE_MPI AUTO CACHE STRING "Ensembles over MPI ranks: AUTO (where found), ON or OFF")
set_property(CACHE GRANPILE_MPI PROPERTY STRINGS AUTO ON OFF)
set(GRANPILE_MPI_FOUND FALSE)
if(GRANPILE_MPI STREQUAL "ON")
  find_package(MPI COMPONENTS CXX REQUIRED)
elseif(GRANPILE_MPI STREQUAL "AUTO")
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(MPI_CXX_FOUND)
  set(GRANPILE_MPI_FOUND TRUE)
endif()
message(STATUS "granpile: ensembles over MPI ranks: ${GRANPILE_MPI_FOUND}")
