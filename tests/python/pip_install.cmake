# pip install --target TARGET of the sources, with Debian's pip and no index, then the installed
# package relaxes a small pile and refuses a bad scenario with the key.
file(REMOVE_RECURSE ${TARGET})
execute_process(COMMAND /usr/bin/python3 -m pip install --no-build-isolation --no-index --quiet
                        --target ${TARGET} ${SOURCE}
                RESULT_VARIABLE installed)
if(NOT installed EQUAL 0)
  message(FATAL_ERROR "pip install failed: ${installed}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${TARGET} /usr/bin/python3 -c
  "import granpile\nr = granpile.run(granpile.Scenario.from_dict({'pile': {'L': 20}}))\nassert r.summary['converged']\ntry:\n    granpile.Scenario.from_dict({'pile': {'L': 2}})\nexcept granpile.InputError as e:\n    assert e.key == 'pile.L'\nprint('installed granpile ran', granpile.__file__)"
  RESULT_VARIABLE ran)
if(NOT ran EQUAL 0)
  message(FATAL_ERROR "the installed package did not run: ${ran}")
endif()
