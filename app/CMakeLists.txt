add_executable(granpile main.cpp ensemble_command.cpp exit_status.cpp output_folder.cpp progress.cpp
                        python_runner.cpp run_command.cpp)
target_link_libraries(granpile PRIVATE granpile::core CLI11::CLI11)
# Where the shipped scenarios and plotting scripts live (overridable at run time).
target_compile_definitions(granpile PRIVATE GRANPILE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
granpile_set_warnings(granpile)
