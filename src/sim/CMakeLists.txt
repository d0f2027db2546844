add_library(hoptune_sim
  actuator_rig.cc
  animation_frames.cc
  animation_gif.cc
  animation_page.cc
  apex_watcher.cc
  build_info.cc
  control_sampler.cc
  controller_state_json.cc
  disturbance.cc
  fsm_source.cc
  gait_library.cc
  gait_metrics.cc
  hardware_export.cc
  hop_detector.cc
  hydraulic_actuator.cc
  hydraulic_force.cc
  input_schedule.cc
  kenken_model.cc
  leg_spring.cc
  model_params.cc
  recording_source.cc
  run_output.cc
  scenario.cc
  sampled_integrator.cc
  simulate_run.cc
  simulation.cc
  speed_sweep.cc
  speed_tracking.cc
  stride_map.cc
  toe_contact.cc
  udp_source.cc
)
hoptune_target_defaults(hoptune_sim)
target_include_directories(hoptune_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include/hoptune>)
target_link_libraries(hoptune_sim
  PUBLIC hoptune_controller hoptune_robot SimTKsimbody SimTKmath SimTKcommon nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)
# The Simbody library configured against (cmake/HoptuneFlags.cmake), for
# `hoptune --version` and `bench`; only this file recompiles when it changes.
set_source_files_properties(build_info.cc PROPERTIES
  COMPILE_DEFINITIONS "HOPTUNE_SIMBODY_DESCRIPTION=\"${HOPTUNE_SIMBODY_DESCRIPTION}\"")
target_link_libraries(hoptune_sim PRIVATE ${CMAKE_DL_LIBS})
