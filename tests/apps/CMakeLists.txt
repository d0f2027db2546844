# End-to-end tests of the programs in apps/: they run the built binaries
# (paths passed in as compile definitions) and talk to hoptune-controller
# over loopback UDP on a port it picks itself.
set(HOPTUNE_APP_BINARIES
  HOPTUNE_CONTROLLER_BINARY="$<TARGET_FILE:hoptune-controller>"
  HOPTUNE_BINARY="$<TARGET_FILE:hoptune>"
  HOPTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Closed loop over UDP against the in-process run (5 s hop at 1 m/s), and the
# replay of its sensor log.
hoptune_add_test(apps_hil_test
  SOURCES hil_test.cc
  LIBS hoptune_sim)
target_compile_definitions(apps_hil_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_hil_test hoptune hoptune-controller)

# hoptune-controller: footprint, refusals, fault injection through the protocol.
hoptune_add_test(apps_controller_binary_test
  SOURCES controller_binary_test.cc
  LIBS hoptune_robot)
target_compile_definitions(apps_controller_binary_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_controller_binary_test hoptune-controller)

# hoptune export as a command.
hoptune_add_test(apps_export_cli_test
  SOURCES export_cli_test.cc
  LIBS hoptune_robot)
target_compile_definitions(apps_export_cli_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_export_cli_test hoptune hoptune-controller)

# simulate --initial with the controller's memory; poincare's basin options.
hoptune_add_test(apps_state_file_cli_test
  SOURCES state_file_cli_test.cc
  LIBS hoptune_sim)
target_compile_definitions(apps_state_file_cli_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_state_file_cli_test hoptune)

# poincare --method regression: the reduced stride map's report.
hoptune_add_test(apps_poincare_regression_cli_test
  SOURCES poincare_regression_cli_test.cc
  LIBS hoptune_sim)
target_compile_definitions(apps_poincare_regression_cli_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_poincare_regression_cli_test hoptune)

# sweep --library: a gait library's set per speed.
hoptune_add_test(apps_sweep_library_cli_test
  SOURCES sweep_library_cli_test.cc
  LIBS hoptune_robot nlohmann_json::nlohmann_json)
target_compile_definitions(apps_sweep_library_cli_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_sweep_library_cli_test hoptune)

# check --shard: refusals and an empty shard (nothing is simulated).
hoptune_add_test(apps_check_cli_test
  SOURCES check_cli_test.cc
  LIBS hoptune_sim)
target_compile_definitions(apps_check_cli_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_check_cli_test hoptune)

# check on recorded runs: simulate/actuator/sweep/poincare record their
# command; check re-runs it and compares (0.2-0.6 s runs).
hoptune_add_test(apps_check_runs_cli_test
  SOURCES check_runs_cli_test.cc
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(apps_check_runs_cli_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_check_runs_cli_test hoptune)

# simulate's outputs: together or not at all, non-UTF-8 titles, stale plots.
hoptune_add_test(apps_simulate_outputs_cli_test
  SOURCES simulate_outputs_cli_test.cc
  LIBS nlohmann_json::nlohmann_json hoptune_common)
target_compile_definitions(apps_simulate_outputs_cli_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_simulate_outputs_cli_test hoptune)

# docs/parameters.md must be what `hoptune params --markdown` prints from the
# field records; after a record changes, regenerate it with that command.
add_test(NAME apps_parameters_doc
  COMMAND hoptune params --markdown --check ${PROJECT_SOURCE_DIR}/docs/parameters.md)

# The command line: NaN and out-of-range values refused with their units,
# usage errors exit 2.
hoptune_add_test(apps_cli_ranges_test
  SOURCES cli_ranges_test.cc
  LIBS hoptune_common)
target_compile_definitions(apps_cli_ranges_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_cli_ranges_test hoptune)

# poincare --study DIR: a result's own stability settings.
hoptune_add_test(apps_poincare_study_cli_test
  SOURCES poincare_study_cli_test.cc
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(apps_poincare_study_cli_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_poincare_study_cli_test hoptune)
hoptune_add_test(apps_stop_cli_test
  SOURCES stop_cli_test.cc
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(apps_stop_cli_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_stop_cli_test hoptune)

# poincare --basin-starts N: the Monte-Carlo basin on the 1.0 m/s gait (a
# short run), its report, replay files and flag refusals.
hoptune_add_test(apps_poincare_basin_mc_cli_test
  SOURCES poincare_basin_mc_cli_test.cc
  LIBS hoptune_common nlohmann_json::nlohmann_json)
target_compile_definitions(apps_poincare_basin_mc_cli_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_poincare_basin_mc_cli_test hoptune)

# simulate --push/--ground-step: refusals and the summary's record.
hoptune_add_test(apps_simulate_disturbance_cli_test
  SOURCES simulate_disturbance_cli_test.cc
  LIBS nlohmann_json::nlohmann_json hoptune_common)
target_compile_definitions(apps_simulate_disturbance_cli_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_simulate_disturbance_cli_test hoptune)

# simulate --library --speed-profile: refusals and a 3 s scheduled run.
hoptune_add_test(apps_simulate_library_cli_test
  SOURCES simulate_library_cli_test.cc
  LIBS hoptune_robot nlohmann_json::nlohmann_json)
target_compile_definitions(apps_simulate_library_cli_test PRIVATE ${HOPTUNE_APP_BINARIES})
add_dependencies(apps_simulate_library_cli_test hoptune)
