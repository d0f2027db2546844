# CI checks on the committed study results: `hoptune check` re-simulates every
# best parameter set under results/ (folders with a study.yaml), recomputes its
# metrics and spectral radius, and fails if an acceptance criterion is not met
# or a recorded number no longer reproduces. The table is also written to the
# build folder for the CI log.
add_test(NAME results_check
  COMMAND hoptune check ${PROJECT_SOURCE_DIR}/results
          --report ${CMAKE_BINARY_DIR}/results_check.md)
# Timeout: 745 s on 2026-12-16, but more than 2400 s on 2026-12-17 on a
# machine that built and ran everything about 2x slower (every check passed
# until the timeout stopped it). 4200 s keeps build plus tests inside CI's
# 90 min on such a machine, and a hang still ends.
set_tests_properties(results_check PROPERTIES
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  TIMEOUT 4200)
