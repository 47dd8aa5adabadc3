add_executable(granpile_tests
  unit/architecture_test.cpp
  unit/contact/contact_law_test.cpp
  unit/contact/area_law_test.cpp
  unit/contact/friction_test.cpp
  unit/shape/convex_polygon_test.cpp
  unit/shape/polygon_overlap_test.cpp
  unit/core/parallel_test.cpp
  unit/neighbor/verlet_list_test.cpp
  unit/integrate/gear5_test.cpp
  unit/scenario/pile_builder_test.cpp
  unit/scenario/pile_disorder_test.cpp
  unit/scenario/scenario_errors_test.cpp
  unit/scenario/fuzz_corpus_test.cpp
  unit/scenario/coarse_start_test.cpp
  unit/scenario/scenario_schema_test.cpp
  unit/analysis/stress_test.cpp
  unit/analysis/coarse_grain_test.cpp
  unit/analysis/radical_cells_test.cpp
  unit/io/atomic_file_test.cpp
  unit/io/checkpoint_test.cpp
  unit/io/csv_tables_test.cpp
  unit/io/vtk_files_test.cpp
  unit/linalg/sparse_cholesky_test.cpp
  unit/linalg/refined_solve_test.cpp
  unit/linalg/amd_ordering_test.cpp
  unit/energy/mirror_symmetry_test.cpp
  physics/collision_test.cpp
  physics/friction_test.cpp
  physics/oblique_collision_test.cpp
  physics/frictional_pile_test.cpp
  physics/resting_disk_test.cpp
  physics/paper_pile_test.cpp
  physics/fire_test.cpp
  physics/polygon_dynamics_test.cpp
  physics/polygon_pile_test.cpp
  physics/newton_test.cpp
  physics/local_relax_test.cpp
  cli/cli_test.cpp
  cli/bad_scenarios_test.cpp
  cli/grains_file_test.cpp
  cli/fields_test.cpp
  cli/restart_test.cpp
  cli/disorder_test.cpp
  cli/run_outputs_test.cpp
  cli/golden_test.cpp
)
target_link_libraries(granpile_tests PRIVATE granpile::core SuiteSparse::AMD GTest::gtest_main GTest::gmock)
target_compile_definitions(granpile_tests PRIVATE
  GRANPILE_BINARY="$<TARGET_FILE:granpile>"
  GRANPILE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  # mpirun, where the build spreads ensembles over MPI ranks; empty otherwise.
  GRANPILE_MPIEXEC="$<$<BOOL:${GRANPILE_MPI_FOUND}>:${MPIEXEC_EXECUTABLE}>")
add_dependencies(granpile_tests granpile)
granpile_set_warnings(granpile_tests)
include(GoogleTest)
gtest_discover_tests(granpile_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Plots and VTK files, checked from Python with Debian's matplotlib and numpy.
add_test(NAME python.outputs
         COMMAND /usr/bin/python3 -m unittest -v test_outputs
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(python.outputs PROPERTIES
                     ENVIRONMENT "GRANPILE_BINARY=$<TARGET_FILE:granpile>;PYTHONDONTWRITEBYTECODE=1")

# The Python module (bindings/), with pytest, where it is built.
if(TARGET granpile_python)
  add_test(NAME python.module
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider test_module.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.module PROPERTIES
                       ENVIRONMENT "GRANPILE_BINARY=$<TARGET_FILE:granpile>;PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1"
                       TIMEOUT 600)
  # pip's way to the same package (setup.py), built anew from the sources into a fresh target.
  add_test(NAME python.pip_install
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DTARGET=${CMAKE_BINARY_DIR}/pip-target
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/python/pip_install.cmake)
  set_tests_properties(python.pip_install PROPERTIES TIMEOUT 1800 RUN_SERIAL TRUE)
endif()
