# CI checks on the committed study results: `hoptune check` re-simulates every
# best parameter set under results/ (folders with a study.yaml), recomputes its
# metrics and spectral radius, and fails if an acceptance criterion is not met
# or a recorded number no longer reproduces. It also re-runs every recorded
# run (characteristic/*, actuator/*, section5/*, poincare/*: the command line
# their summary.json, sweep.json or stability.json records) and compares its
# numbers; each such folder is one item. Each shard's table is also written
# to the build folder for the CI log.
#
# The work is split into shards over the (folder, speed) items (`--shard K/N`,
# item i in shard i mod N), which together check every item exactly once, so
# `ctest -j` runs them side by side. One serial run left a core idle for much
# of its time: single-set folders re-simulate one 20 s run on one thread, and a
# regression's settle and averaged orbit are serial strides.
set(HOPTUNE_CHECK_SHARDS 4 CACHE STRING "Number of results_check shards")
math(EXPR _last "${HOPTUNE_CHECK_SHARDS} - 1")
foreach(k RANGE ${_last})
  math(EXPR _k1 "${k} + 1")
  set(_name results_check_${_k1}_of_${HOPTUNE_CHECK_SHARDS})
  add_test(NAME ${_name}
    COMMAND hoptune check ${PROJECT_SOURCE_DIR}/results
            --shard ${_k1}/${HOPTUNE_CHECK_SHARDS}
            --report ${CMAKE_BINARY_DIR}/${_name}.md)
  # COST puts the shards first in ctest's queue, so the short unit tests fill
  # the gaps instead of leaving a shard to run alone at the end. Measured on
  # 2026-12-18 (fresh clone of a8ca60a, the fast engine of issue 16, ctest -j2,
  # two shards at a time): 98, 60, 164 and 78 s, the whole suite 246 s (it was
  # 686-1206 s per shard and 2090 s in all on 2026-12-17). Timeout 1200 s:
  # about seven times the longest shard, so a much slower machine still
  # passes and a hang still ends.
  set_tests_properties(${_name} PROPERTIES
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COST 1000
    TIMEOUT 1200)
endforeach()
