# hoptune_poincare: Poincaré-map limit-cycle analysis on a generic ReturnMap:
# fixed point, finite-difference and regression Jacobians, Floquet
# multipliers, decay check, basin, step-size study, plots. Parallel with
# OpenMP (one map per thread), and over MPI ranks through hoptune_parallel.
# Eigen, OpenMP, nlohmann_json, hoptune_common and hoptune_parallel only:
# nothing of Kenken and no Simbody.
add_library(hoptune_poincare
  attractor_basin.h
  attractor_basin.cc
  basin.h
  basin.cc
  decay_check.h
  decay_check.cc
  fixed_point.h
  fixed_point.cc
  floquet.h
  floquet.cc
  jacobian.h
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
  step_size_study.h
  step_size_study.cc)
add_library(hoptune::poincare ALIAS hoptune_poincare)
hoptune_target_defaults(hoptune_poincare)
target_include_directories(hoptune_poincare PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include/hoptune>)
target_link_libraries(hoptune_poincare
  PUBLIC hoptune_common hoptune_parallel Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
