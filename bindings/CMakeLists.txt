# The Python module `granpile` (pybind11), into the build's python/ folder:
#   PYTHONPATH=build/release/python /usr/bin/python3 -c 'import granpile'
pybind11_add_module(granpile_python MODULE module.cpp)
set_target_properties(granpile_python PROPERTIES OUTPUT_NAME granpile
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(granpile_python PRIVATE granpile::core)
