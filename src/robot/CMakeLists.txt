# hoptune_robot: the runtime on the robot's computer around the control law:
# the hardware parameter file and its limits, the robot's own limits file,
# the frame protocol, the safety monitor, the 2 kHz loop that combines them,
# recorded streams and UDP.
# Standard library, POSIX sockets and, privately, yaml-cpp.
add_library(hoptune_robot
  event_log.h
  event_log.cc
  frame_protocol.h
  frame_protocol.cc
  hardware_limits.h
  hardware_limits.cc
  hardware_params.h
  hardware_params.cc
  log_queue.h
  log_queue.cc
  log_rate_limit.h
  log_rate_limit.cc
  robot_link.h
  robot_link.cc
  robot_limits.h
  robot_limits.cc
  robot_loop.h
  robot_loop.cc
  safety_monitor.h
  safety_monitor.cc
  stream_log.h
  stream_log.cc
  udp_link.h
  udp_link.cc)
add_library(hoptune::robot ALIAS hoptune_robot)
hoptune_target_defaults(hoptune_robot)
target_include_directories(hoptune_robot PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include/hoptune>)
target_link_libraries(hoptune_robot PUBLIC hoptune_controller PRIVATE yaml-cpp)
