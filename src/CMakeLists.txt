add_library(granpile_core STATIC
  granpile/core/thread_environment.cpp
  granpile/shape/convex_polygon.cpp
  granpile/shape/polygon_overlap.cpp
  granpile/contact/law_registry.cpp
  granpile/contact/pair_forces.cpp
  granpile/neighbor/verlet_list.cpp
  granpile/integrate/gear5.cpp
  granpile/integrate/gear5_stability.cpp
  granpile/relax/pile_system.cpp
  granpile/relax/relaxer.cpp
  granpile/relax/minimum_check.cpp
  granpile/relax/md_relax.cpp
  granpile/relax/fire_relax.cpp
  granpile/relax/newton_direction.cpp
  granpile/relax/simulation.cpp
  granpile/energy/pile_energy.cpp
  granpile/relax/newton_relax.cpp
  granpile/relax/local_relax.cpp
  granpile/linalg/sparse_cholesky.cpp
  granpile/linalg/graph_compression.cpp
  granpile/linalg/amd_ordering.cpp
  granpile/linalg/fill_ordering.cpp
  granpile/energy/mirror_symmetry.cpp
  granpile/linalg/supernodal_halves.cpp
  granpile/linalg/single_supernodal.cpp
  granpile/linalg/refined_solve.cpp
  granpile/linalg/blas_setup.cpp
  granpile/scenario/pile_builder.cpp
  granpile/scenario/pile_disorder.cpp
  granpile/scenario/scenario_schema.cpp
  granpile/scenario/scenario_parser.cpp
  granpile/scenario/run_plan.cpp
  granpile/scenario/friction_plan.cpp
  granpile/scenario/file_plan.cpp
  granpile/scenario/file_builder.cpp
  granpile/scenario/run_folder.cpp
  granpile/scenario/coarse_start.cpp
  granpile/analysis/stress.cpp
  granpile/analysis/coarse_grain.cpp
  granpile/analysis/ensemble_profile.cpp
  granpile/analysis/pile_analysis.cpp
  granpile/analysis/radical_cells.cpp
  granpile/io/atomic_file.cpp
  granpile/io/input_file.cpp
  granpile/io/rows_csv_reader.cpp
  granpile/io/grains_csv_reader.cpp
  granpile/io/csv_columns.cpp
  granpile/io/csv_tables.cpp
  granpile/io/vtk_files.cpp
  granpile/io/checkpoint.cpp
  granpile/scenario/run_scenario.cpp
)
add_library(granpile::core ALIAS granpile_core)
target_include_directories(granpile_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(granpile_core PUBLIC cxx_std_20)
# No FMA contraction: results must not depend on what the compiler fuses.
target_compile_options(granpile_core PUBLIC -ffp-contract=off)
# granpile_openmp must come before SuiteSparse::CHOLMOD, so that CHOLMOD's OpenMP calls bind to
# LLVM's runtime (cmake/Dependencies.cmake; tests/unit/core/parallel_test.cpp checks it).
target_link_libraries(granpile_core PUBLIC fmt::fmt nlohmann_json::nlohmann_json granpile_openmp
                                     Eigen3::Eigen
                                     PRIVATE tomlplusplus::tomlplusplus SuiteSparse::CHOLMOD SuiteSparse::AMD
                                     SuiteSparse::SuiteSparseConfig LAPACK::LAPACK BLAS::BLAS
                                     CGAL::CGAL)
target_compile_definitions(granpile_core PUBLIC GRANPILE_VERSION="${PROJECT_VERSION}")
# The Python module links the library into a shared object.
if(GRANPILE_PYTHON_FOUND)
  set_target_properties(granpile_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
granpile_set_warnings(granpile_core)
granpile_set_sanitizers(granpile_core)
