# Tests of src/optimize (the Kenken studies and the search layer), one
# executable per concept.

# The Kenken gait-stability layer on closed-form maps (tests/poincare's
# test_maps.h).
hoptune_add_test(optimize_gait_stability_test
  SOURCES gait_stability_test.cc
  LIBS hoptune_optimize hoptune_poincare_validation)

# The generic search layer on problems with known optima.
hoptune_add_test(optimize_search_test
  SOURCES search_test.cc
  LIBS hoptune_search OpenMP::OpenMP_CXX)

# Studies (issue 5): the strict study file, the ensemble and the candidate
# evaluator, the runner (unit box, thread determinism, checkpoint replay),
# `hoptune check`, and kill -9 / --resume of the real binary. Each test
# keeps its Kenken runs to 1-1.5 s of simulated time.
hoptune_add_test(optimize_study_test
  SOURCES study_test.cc
  LIBS hoptune_optimize)
# The input rules of common/yaml_reader.h for every kind of input file
# (model, FSM parameters, scenario, study, hardware); no simulation.
hoptune_add_test(optimize_input_rules_test
  SOURCES input_rules_test.cc
  LIBS hoptune_optimize hoptune_robot)
hoptune_add_test(optimize_study_evaluator_test
  SOURCES candidate_evaluator_test.cc
  LIBS hoptune_optimize)
hoptune_add_test(optimize_study_runner_test
  SOURCES study_runner_test.cc
  LIBS hoptune_optimize)
hoptune_add_test(optimize_study_check_test
  SOURCES study_check_test.cc
  LIBS hoptune_optimize)
# A study's Monte-Carlo basin and acceptance.beat_start: the section, the
# report phase and the check's rows (a 4-start basin of the 1.0 m/s gait).
hoptune_add_test(optimize_study_basin_test
  SOURCES study_basin_test.cc
  LIBS hoptune_optimize)
# The checkpoint file: round trip, refusals, the hash; no simulation.
hoptune_add_test(optimize_study_checkpoint_test
  SOURCES study_checkpoint_test.cc
  LIBS hoptune_optimize)
# The report formatters on hand-made results; no simulation.
hoptune_add_test(optimize_study_reports_test
  SOURCES study_reports_test.cc
  LIBS hoptune_optimize)
# check on recorded runs (run_check.h): comparison, folders, refusals; no simulation.
hoptune_add_test(optimize_run_check_test
  SOURCES run_check_test.cc
  LIBS hoptune_optimize)
hoptune_add_test(optimize_study_resume_test
  SOURCES study_resume_test.cc
  LIBS nlohmann_json::nlohmann_json)
# The accuracy contract's stability clause: the fast gait's radius with the
# reference integrator inside its committed interval (minutes of strides).
hoptune_add_test(optimize_radius_contract_test
  SOURCES radius_contract_test.cc
  LIBS hoptune_optimize)
# The speed-transition acceptance of a gait library: the study entry and
# its check row (a 1 s best-set run and a 3 s transition per check).
hoptune_add_test(optimize_library_transition_test
  SOURCES library_transition_test.cc
  LIBS hoptune_optimize)
foreach(t optimize_library_transition_test optimize_study_test optimize_input_rules_test optimize_study_evaluator_test optimize_study_runner_test
          optimize_study_check_test optimize_study_basin_test optimize_study_checkpoint_test optimize_study_reports_test
          optimize_run_check_test optimize_study_resume_test optimize_radius_contract_test)
  # study_test_support.h: the data files of a test run by hand, outside CTest.
  target_compile_definitions(${t} PRIVATE HOPTUNE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_compile_definitions(optimize_study_resume_test PRIVATE
  HOPTUNE_BINARY="$<TARGET_FILE:hoptune>")
add_dependencies(optimize_study_resume_test hoptune)
hoptune_add_test(optimize_malformed_corpus_test
  SOURCES malformed_corpus_test.cc
  LIBS hoptune_optimize hoptune_robot)
target_compile_definitions(optimize_malformed_corpus_test PRIVATE HOPTUNE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Disturbances in studies (issue 17): the study's disturbance scenarios and
# the push-recovery acceptance criterion on a committed library gait.
hoptune_add_test(optimize_disturbance_study_test
  SOURCES disturbance_study_test.cc
  LIBS hoptune_optimize)
target_compile_definitions(optimize_disturbance_study_test PRIVATE HOPTUNE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
