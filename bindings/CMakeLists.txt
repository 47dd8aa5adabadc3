# The Python package `granpile` (pybind11): the compiled module `_granpile` and the package's
# __init__.py, in the build's python/granpile/ folder:
#   PYTHONPATH=build/release/python /usr/bin/python3 -c 'import granpile'
# The module finds LLVM's OpenMP runtime and the libgomp alias of cmake/Dependencies.cmake beside
# itself (a pip install copies the alias there, setup.py) or in the build tree.
set(package ${CMAKE_BINARY_DIR}/python/granpile)
pybind11_add_module(granpile_python MODULE module.cpp)
set_target_properties(granpile_python PROPERTIES OUTPUT_NAME _granpile
                      LIBRARY_OUTPUT_DIRECTORY ${package}
                      BUILD_RPATH "$ORIGIN;$ORIGIN/../../openmp")
target_link_libraries(granpile_python PRIVATE granpile::core)
add_custom_command(TARGET granpile_python POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different
                           ${CMAKE_CURRENT_SOURCE_DIR}/granpile/__init__.py ${package}/__init__.py)
