# hoptune_controller: the FSM control law of Table 2 (eqs. 15-22), pure C++
# with no simulator and no I/O. The simulation and the robot run this code.
# yaml-cpp is private: it reads FSM parameter files.
add_library(hoptune_controller
  controller_io.h
  four_bar.h
  four_bar.cc
  fsm_controller.h
  fsm_controller.cc
  fsm_params.h
  fsm_params.cc
  gait_schedule.h
  gait_schedule.cc
  rate_estimator.h
  rate_estimator.cc
  speed_profile.h
  speed_profile.cc)
add_library(hoptune::controller ALIAS hoptune_controller)
hoptune_target_defaults(hoptune_controller)
target_include_directories(hoptune_controller PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include/hoptune>)
target_link_libraries(hoptune_controller PUBLIC hoptune_common PRIVATE yaml-cpp)
