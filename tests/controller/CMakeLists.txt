# Tests of src/controller (the control law), one executable per source file.
#
# The GoogleTest suites are named after their executable
# (TEST(controller_four_bar, ...)) so that the CTest names that
# gtest_discover_tests derives from them, "controller_four_bar.<test>",
# are selected by `ctest -R controller`.
hoptune_add_test(controller_four_bar_test
  SOURCES four_bar_test.cc
  LIBS hoptune_controller)
hoptune_add_test(controller_fsm_params_test
  SOURCES fsm_params_test.cc
  LIBS hoptune_controller)
hoptune_add_test(controller_rate_estimator_test
  SOURCES rate_estimator_test.cc
  LIBS hoptune_controller)
hoptune_add_test(controller_fsm_controller_test
  SOURCES fsm_controller_test.cc
  LIBS hoptune_controller)
# Speed profiles and the gait schedule (issue 17, speed transitions).
hoptune_add_test(controller_speed_profile_test
  SOURCES speed_profile_test.cc
  LIBS hoptune_controller)
hoptune_add_test(controller_gait_schedule_test
  SOURCES gait_schedule_test.cc
  LIBS hoptune_controller)
