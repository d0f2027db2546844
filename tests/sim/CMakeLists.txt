# Simulator tests: one executable per source file of src/sim they exercise.
hoptune_add_test(sim_model_params_test
  SOURCES model_params_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_hydraulic_actuator_test
  SOURCES hydraulic_actuator_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_kenken_model_test
  SOURCES kenken_model_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_energy_test
  SOURCES energy_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_convergence_test
  SOURCES convergence_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_input_schedule_test
  SOURCES input_schedule_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_release_smoke_test
  SOURCES release_smoke_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_simulation_test
  SOURCES simulation_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_actuator_rig_test
  SOURCES actuator_rig_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_hop_detector_test
  SOURCES hop_detector_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_toe_contact_test
  SOURCES toe_contact_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_control_sampler_test
  SOURCES control_sampler_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_four_bar_geometry_test
  SOURCES four_bar_geometry_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_stride_map_test
  SOURCES stride_map_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_closed_loop_test
  SOURCES closed_loop_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_hardware_export_test
  SOURCES hardware_export_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_udp_source_test
  SOURCES udp_source_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_sampled_integrator_test
  SOURCES sampled_integrator_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_accuracy_contract_test
  SOURCES accuracy_contract_test.cc
  LIBS hoptune_sim)
# Scenario files through the strict reader (common/yaml_reader.h).
hoptune_add_test(sim_scenario_test
  SOURCES scenario_test.cc
  LIBS hoptune_sim)
# State files: format, types and plausibility before a run.
hoptune_add_test(sim_state_file_test
  SOURCES state_file_test.cc
  LIBS hoptune_sim)
# The gait viewer: frames, the self-contained page and the GIF (a 1.5 s
# closed-loop hop).
hoptune_add_test(sim_animation_test
  SOURCES animation_test.cc
  LIBS hoptune_sim)
hoptune_add_test(sim_run_output_test
  SOURCES run_output_test.cc
  LIBS hoptune_sim)
# Disturbances (issue 17): the push and ground-step grammar, the phase
# detector, and pushes and steps in runs against analytic ballistic flight.
hoptune_add_test(sim_disturbance_test
  SOURCES disturbance_test.cc
  LIBS hoptune_sim)
# A gait library scheduled over a speed profile (issue 17): swaps only at
# flight apexes, bit-identical to the plain FSM when the set never changes.
hoptune_add_test(sim_gait_schedule_run_test
  SOURCES gait_schedule_run_test.cc
  LIBS hoptune_sim)
