# Tests of src/optimize, one executable per concept.
#
# The validation models (rimless wheel, Garcia's simplest walker, a
# conservative SLIP hopper) and their Dormand–Prince integrator are test
# support, compiled once into a small static library.
add_library(hoptune_optimize_validation STATIC
  dormand_prince.h
  dormand_prince.cc
  test_maps.h
  validation_models.h
  validation_models.cc)
hoptune_target_defaults(hoptune_optimize_validation)
target_include_directories(hoptune_optimize_validation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hoptune_optimize_validation PUBLIC hoptune_optimize)

# Library unit tests on closed-form maps (exact Jacobians and multipliers).
hoptune_add_test(optimize_map_pool_test
  SOURCES map_pool_test.cc
  LIBS hoptune_optimize_validation)
hoptune_add_test(optimize_fixed_point_test
  SOURCES fixed_point_test.cc
  LIBS hoptune_optimize_validation)
hoptune_add_test(optimize_floquet_test
  SOURCES floquet_test.cc
  LIBS hoptune_optimize_validation)
hoptune_add_test(optimize_poincare_test
  SOURCES poincare_test.cc
  LIBS hoptune_optimize_validation)
hoptune_add_test(optimize_gait_stability_test
  SOURCES gait_stability_test.cc
  LIBS hoptune_optimize_validation)
hoptune_add_test(optimize_regression_jacobian_test
  SOURCES regression_jacobian_test.cc
  LIBS hoptune_optimize_validation)

# The test-support integrator itself.
hoptune_add_test(optimize_dormand_prince_test
  SOURCES dormand_prince_test.cc
  LIBS hoptune_optimize_validation)

# Validation against published and analytic multipliers.
hoptune_add_test(optimize_rimless_wheel_test
  SOURCES rimless_wheel_test.cc
  LIBS hoptune_optimize_validation)
hoptune_add_test(optimize_simplest_walker_test
  SOURCES simplest_walker_test.cc
  LIBS hoptune_optimize_validation)
hoptune_add_test(optimize_slip_test
  SOURCES slip_test.cc
  LIBS hoptune_optimize_validation)
hoptune_add_test(optimize_determinism_test
  SOURCES determinism_test.cc
  LIBS hoptune_optimize_validation)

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
hoptune_add_test(optimize_study_evaluator_test
  SOURCES candidate_evaluator_test.cc
  LIBS hoptune_optimize)
hoptune_add_test(optimize_study_runner_test
  SOURCES study_runner_test.cc
  LIBS hoptune_optimize)
hoptune_add_test(optimize_study_check_test
  SOURCES study_check_test.cc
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
foreach(t optimize_study_test optimize_study_evaluator_test optimize_study_runner_test
          optimize_study_check_test optimize_run_check_test optimize_study_resume_test
          optimize_radius_contract_test)
  # study_test_support.h: the data files of a test run by hand, outside CTest.
  target_compile_definitions(${t} PRIVATE HOPTUNE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_compile_definitions(optimize_study_resume_test PRIVATE
  HOPTUNE_BINARY="$<TARGET_FILE:hoptune>")
add_dependencies(optimize_study_resume_test hoptune)
