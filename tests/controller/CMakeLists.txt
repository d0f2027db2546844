# Tests of src/controller, one executable per source file.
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

# The robot-side pieces of issue 6 (hardware file, frame protocol, safety
# monitor, robot loop, recorded streams); hardware_test_data.h holds their
# shared test data.
hoptune_add_test(controller_checksum_test
  SOURCES checksum_test.cc
  LIBS hoptune_controller)
hoptune_add_test(controller_exact_number_test
  SOURCES exact_number_test.cc
  LIBS hoptune_controller)
hoptune_add_test(controller_hardware_limits_test
  SOURCES hardware_limits_test.cc
  LIBS hoptune_controller)
hoptune_add_test(controller_hardware_params_test
  SOURCES hardware_params_test.cc
  LIBS hoptune_controller)
hoptune_add_test(controller_frame_protocol_test
  SOURCES frame_protocol_test.cc
  LIBS hoptune_controller)
hoptune_add_test(controller_safety_monitor_test
  SOURCES safety_monitor_test.cc
  LIBS hoptune_controller)
hoptune_add_test(controller_robot_loop_test
  SOURCES robot_loop_test.cc
  LIBS hoptune_controller)
hoptune_add_test(controller_stream_log_test
  SOURCES stream_log_test.cc
  LIBS hoptune_controller)
