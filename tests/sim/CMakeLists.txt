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
