# The Python module's tests (tests/python/*.py): pytest, with the interpreter
# the module was built for (cmake/HoptunePython.cmake), one CTest test per
# file so that `ctest -j` runs them side by side:
#   python_simulate   simulate against `hoptune simulate` (same summary.json,
#                     same time series), errors, the GIL
#   python_study      load_study on committed results
#   python_stability  stability reproduces a committed spectral radius
#   python_example    docs/examples/python_quickstart.py runs
#   python_installed  the module as `cmake --install` puts it (the install.prefix
#                     fixture of tests/install) imports and simulates
# No cache or bytecode is written into the source tree.
set(_env
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
  "PYTHONDONTWRITEBYTECODE=1"
  "HOPTUNE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "HOPTUNE_BINARY=$<TARGET_FILE:hoptune>")
set(_pytest ${HOPTUNE_PYTHON_EXECUTABLE} -m pytest -p no:cacheprovider -q
    --rootdir=${CMAKE_CURRENT_SOURCE_DIR})

foreach(_name simulate study stability example)
  add_test(NAME python_${_name}
    COMMAND ${_pytest} ${CMAKE_CURRENT_SOURCE_DIR}/test_${_name}.py)
  set_tests_properties(python_${_name} PROPERTIES
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    ENVIRONMENT "${_env}"
    LABELS python
    TIMEOUT 600)
endforeach()
# The two with a stability analysis (about 20-40 s each) start early.
set_tests_properties(python_stability python_example PROPERTIES COST 500)

set(_installed_env ${_env})
list(TRANSFORM _installed_env REPLACE "^PYTHONPATH=.*"
     "PYTHONPATH=${PROJECT_BINARY_DIR}/install-test/${HOPTUNE_PYTHON_INSTALL_DIR}")
add_test(NAME python_installed
  COMMAND ${HOPTUNE_PYTHON_EXECUTABLE} -c
    "import hoptune, sys; r = hoptune.simulate(duration=0.2); assert hoptune.__file__.startswith(sys.argv[1]), hoptune.__file__; print('installed', hoptune.__file__, len(r['t']))"
    ${PROJECT_BINARY_DIR}/install-test/${HOPTUNE_PYTHON_INSTALL_DIR})
set_tests_properties(python_installed PROPERTIES
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  ENVIRONMENT "${_installed_env}"
  FIXTURES_REQUIRED hoptune_install_prefix
  LABELS python)
