# Tests of src/robot (the runtime around the law: hardware file and limits,
# frame protocol, safety monitor, robot loop, recorded streams), one
# executable per source file, suites named robot_<file> for `ctest -R robot`.
# hardware_test_data.h holds their shared test data.
hoptune_add_test(robot_hardware_limits_test
  SOURCES hardware_limits_test.cc
  LIBS hoptune_robot)
hoptune_add_test(robot_hardware_params_test
  SOURCES hardware_params_test.cc
  LIBS hoptune_robot)
hoptune_add_test(robot_frame_protocol_test
  SOURCES frame_protocol_test.cc
  LIBS hoptune_robot)
hoptune_add_test(robot_safety_monitor_test
  SOURCES safety_monitor_test.cc
  LIBS hoptune_robot)
hoptune_add_test(robot_robot_loop_test
  SOURCES robot_loop_test.cc
  LIBS hoptune_robot)
hoptune_add_test(robot_stream_log_test
  SOURCES stream_log_test.cc
  LIBS hoptune_robot)
hoptune_add_test(robot_log_queue_test
  SOURCES log_queue_test.cc
  LIBS hoptune_robot)
hoptune_add_test(robot_log_rate_limit_test
  SOURCES log_rate_limit_test.cc
  LIBS hoptune_robot)
hoptune_add_test(robot_event_log_test
  SOURCES event_log_test.cc
  LIBS hoptune_robot)
hoptune_add_test(robot_robot_link_test
  SOURCES robot_link_test.cc
  LIBS hoptune_robot)
hoptune_add_test(robot_robot_limits_test
  SOURCES robot_limits_test.cc
  LIBS hoptune_robot)
