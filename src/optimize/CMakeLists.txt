# hoptune_optimize: Poincaré-map limit-cycle analysis (fixed point, Jacobian,
# Floquet multipliers, decay check, basin) on a generic ReturnMap, parallel
# with OpenMP (one map per thread). The Kenken return map is built on it.
add_library(hoptune_optimize
  basin.h
  basin.cc
  candidate_evaluator.h
  candidate_evaluator.cc
  decay_check.h
  decay_check.cc
  fixed_point.h
  fixed_point.cc
  floquet.h
  floquet.cc
  gait_stability.h
  gait_stability.cc
  jacobian.h
  kenken_return_map.h
  kenken_return_map.cc
  jacobian.cc
  map_pool.h
  map_pool.cc
  poincare.h
  poincare.cc
  poincare_plots.h
  poincare_plots.cc
  regression_jacobian.h
  regression_jacobian.cc
  return_map.h
  return_map.cc
  run_check.h
  run_check.cc
  step_size_study.h
  step_size_study.cc
  study.h
  study.cc
  study_check.h
  study_check.cc
  study_compare.h
  study_compare.cc
  study_runner.h
  study_runner.cc)
add_library(hoptune::optimize ALIAS hoptune_optimize)
hoptune_target_defaults(hoptune_optimize)
target_include_directories(hoptune_optimize PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hoptune_optimize
  PUBLIC hoptune_sim hoptune_search Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)

# The generic search layer (NLopt, CMA-ES, Ipopt), its own target.
add_subdirectory(search)
