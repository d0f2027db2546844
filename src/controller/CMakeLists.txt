# hoptune_controller: the code that runs on the robot. It depends on the C++
# standard library and, privately, on yaml-cpp for its parameter file.
add_library(hoptune_controller
  controller_io.h
  four_bar.h
  four_bar.cc
  fsm_controller.h
  fsm_controller.cc
  fsm_params.h
  fsm_params.cc
  rate_estimator.h
  rate_estimator.cc)
add_library(hoptune::controller ALIAS hoptune_controller)
hoptune_target_defaults(hoptune_controller)
target_include_directories(hoptune_controller PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hoptune_controller PRIVATE yaml-cpp)
