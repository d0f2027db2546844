# Tests of src/poincare, one executable per concept; they link
# hoptune_poincare and no Simbody.
#
# The validation models (rimless wheel, Garcia's simplest walker, a
# conservative SLIP hopper) and their Dormand–Prince integrator are test
# support, compiled once into a small static library; test_maps.h holds
# closed-form maps (also used by tests/optimize).
add_library(hoptune_poincare_validation STATIC
  dormand_prince.h
  dormand_prince.cc
  test_maps.h
  validation_models.h
  validation_models.cc)
hoptune_target_defaults(hoptune_poincare_validation)
target_include_directories(hoptune_poincare_validation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hoptune_poincare_validation PUBLIC hoptune_poincare)

# Library unit tests on closed-form maps (exact Jacobians and multipliers).
hoptune_add_test(poincare_map_pool_test
  SOURCES map_pool_test.cc
  LIBS hoptune_poincare_validation)
hoptune_add_test(poincare_fixed_point_test
  SOURCES fixed_point_test.cc
  LIBS hoptune_poincare_validation)
hoptune_add_test(poincare_floquet_test
  SOURCES floquet_test.cc
  LIBS hoptune_poincare_validation)
hoptune_add_test(poincare_poincare_test
  SOURCES poincare_test.cc
  LIBS hoptune_poincare_validation)
hoptune_add_test(poincare_regression_jacobian_test
  SOURCES regression_jacobian_test.cc
  LIBS hoptune_poincare_validation)
# Monte-Carlo basin with attractor classification, validated on a map with
# a fixed point, period-2 and period-4 orbits of known basins.
hoptune_add_test(poincare_attractor_basin_test
  SOURCES attractor_basin_test.cc
  LIBS hoptune_poincare_validation)

# The test-support integrator itself.
hoptune_add_test(poincare_dormand_prince_test
  SOURCES dormand_prince_test.cc
  LIBS hoptune_poincare_validation)

# Validation against published and analytic multipliers.
hoptune_add_test(poincare_rimless_wheel_test
  SOURCES rimless_wheel_test.cc
  LIBS hoptune_poincare_validation)
hoptune_add_test(poincare_simplest_walker_test
  SOURCES simplest_walker_test.cc
  LIBS hoptune_poincare_validation)
hoptune_add_test(poincare_slip_test
  SOURCES slip_test.cc
  LIBS hoptune_poincare_validation)
hoptune_add_test(poincare_determinism_test
  SOURCES determinism_test.cc
  LIBS hoptune_poincare_validation)
