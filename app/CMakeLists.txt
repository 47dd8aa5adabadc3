add_executable(granpile main.cpp ensemble_command.cpp ensemble_files.cpp ensemble_merge.cpp
                        exit_status.cpp output_folder.cpp progress.cpp python_runner.cpp
                        reproduce_disorder.cpp run_command.cpp fields_command.cpp)
target_link_libraries(granpile PRIVATE granpile::core CLI11::CLI11)
# Ensembles spread over MPI ranks where the build finds MPI (GRANPILE_MPI), one process otherwise.
if(GRANPILE_MPI_FOUND)
  target_sources(granpile PRIVATE ranks_mpi.cpp)
  target_link_libraries(granpile PRIVATE MPI::MPI_CXX)
else()
  target_sources(granpile PRIVATE ranks_single.cpp)
endif()
# Where the shipped scenarios and plotting scripts live (overridable at run time).
target_compile_definitions(granpile PRIVATE GRANPILE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
granpile_set_warnings(granpile)
