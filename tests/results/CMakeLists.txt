# CI checks on the committed study results: `hoptune check` re-simulates every
# best parameter set under results/ (folders with a study.yaml), recomputes its
# metrics and spectral radius, and fails if an acceptance criterion is not met
# or a recorded number no longer reproduces. The table is also written to the
# build folder for the CI log.
add_test(NAME results_check
  COMMAND hoptune check ${PROJECT_SOURCE_DIR}/results
          --report ${CMAKE_BINARY_DIR}/results_check.md)
set_tests_properties(results_check PROPERTIES
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  TIMEOUT 2400)
