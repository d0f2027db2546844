# hoptune_controller: the code that runs on the robot. It depends on the C++
# standard library, POSIX sockets (udp_link) and, privately, on yaml-cpp for
# its parameter files.
add_library(hoptune_controller
  controller_io.h
  four_bar.h
  four_bar.cc
  fsm_controller.h
  fsm_controller.cc
  fsm_params.h
  fsm_params.cc
  rate_estimator.h
  rate_estimator.cc
  # Robot side (issue 6): hardware parameter file, frame protocol, safety
  # layer, the loop that combines them, recorded streams, UDP.
  checksum.h
  checksum.cc
  exact_number.h
  exact_number.cc
  frame_protocol.h
  frame_protocol.cc
  hardware_limits.h
  hardware_limits.cc
  hardware_params.h
  hardware_params.cc
  robot_loop.h
  robot_loop.cc
  safety_monitor.h
  safety_monitor.cc
  stream_log.h
  stream_log.cc
  udp_link.h
  udp_link.cc)
add_library(hoptune::controller ALIAS hoptune_controller)
hoptune_target_defaults(hoptune_controller)
target_include_directories(hoptune_controller PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hoptune_controller PRIVATE yaml-cpp)
