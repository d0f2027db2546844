# hoptune_optimize: the Kenken studies: the apex return map of the simulated
# robot (built on hoptune_poincare), the candidate evaluator, study files,
# the runner, its checks and comparisons.
add_library(hoptune_optimize
  candidate_evaluator.h
  candidate_evaluator.cc
  gait_stability.h
  gait_stability.cc
  gait_basin.h
  gait_basin.cc
  kenken_return_map.h
  kenken_return_map.cc
  library_transition.h
  library_transition.cc
  result_folder.h
  result_folder.cc
  scenario_score_codec.h
  scenario_score_codec.cc
  run_check.h
  run_check.cc
  study.h
  study.cc
  study_acceptance.h
  study_acceptance.cc
  study_check.h
  study_check.cc
  study_checkpoint.h
  study_checkpoint.cc
  study_compare.h
  study_compare.cc
  study_reports.h
  study_reports.cc
  study_runner.h
  study_runner.cc
  study_search.h
  study_search.cc)
add_library(hoptune::optimize ALIAS hoptune_optimize)
hoptune_target_defaults(hoptune_optimize)
target_include_directories(hoptune_optimize PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include/hoptune>)
target_link_libraries(hoptune_optimize
  PUBLIC hoptune_sim hoptune_poincare hoptune_parallel hoptune_search Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)

# The generic search layer (NLopt, CMA-ES, Ipopt), its own target.
add_subdirectory(search)
