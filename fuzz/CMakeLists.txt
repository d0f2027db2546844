# fuzz/: one libFuzzer target per parser of untrusted input (docs/fuzzing.md).
#
# The same sources build two ways:
#  - HOPTUNE_FUZZ=ON (clang, tools/fuzz.sh): fuzz_<name>, linked with
#    -fsanitize=fuzzer; every hoptune library it uses is compiled with the
#    fuzzer's coverage and ASan/UBSan (the top-level CMakeLists.txt);
#  - the normal build with tests on: fuzz_<name>_replay, the target linked
#    with replay_main.cc instead of libFuzzer, and the CTest test
#    fuzz_replay_<name> that runs every file of corpus/<name>/ through it.

# hoptune_fuzz_target(<name> SOURCES <files...> LIBS <targets...>)
function(hoptune_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(HOPTUNE_FUZZ)
    set(exe fuzz_${name})
    add_executable(${exe} ${ARG_SOURCES})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe fuzz_${name}_replay)
    add_executable(${exe} replay_main.cc ${ARG_SOURCES})
    add_test(NAME fuzz_replay_${name}
             COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    # The whole corpus (at most ~300 small files) replays in well under a
    # second per target (a few seconds under ASan); 30 s is a hang, not a
    # slow machine. replay_main.cc also limits each input to 10 s.
    set_tests_properties(fuzz_replay_${name} PROPERTIES
      TIMEOUT 30
      LABELS fuzz
      ENVIRONMENT "HOPTUNE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endif()
  hoptune_target_defaults(${exe})
  target_compile_definitions(${exe} PRIVATE HOPTUNE_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${exe} PRIVATE ${ARG_LIBS})
endfunction()

# The model reader needs only hoptune_common and yaml-cpp, so its target
# compiles model_params.cc itself and links no Simbody. Should that file
# come to need more of src/sim, link hoptune_sim instead.
hoptune_fuzz_target(model_params
  SOURCES model_params_fuzz.cc ${PROJECT_SOURCE_DIR}/src/sim/model_params.cc
  LIBS hoptune_common yaml-cpp)
hoptune_fuzz_target(fsm_params SOURCES fsm_params_fuzz.cc LIBS hoptune_controller)
hoptune_fuzz_target(hardware_params SOURCES hardware_params_fuzz.cc LIBS hoptune_robot)
hoptune_fuzz_target(hardware_sealed SOURCES hardware_sealed_fuzz.cc LIBS hoptune_robot)
hoptune_fuzz_target(robot_limits SOURCES robot_limits_fuzz.cc LIBS hoptune_robot)
hoptune_fuzz_target(frame SOURCES frame_fuzz.cc LIBS hoptune_robot)
hoptune_fuzz_target(frame_sealed SOURCES frame_sealed_fuzz.cc LIBS hoptune_robot)
hoptune_fuzz_target(sensor_log SOURCES sensor_log_fuzz.cc LIBS hoptune_robot)
hoptune_fuzz_target(command_log SOURCES command_log_fuzz.cc LIBS hoptune_robot)
# Simbody-linked targets.
hoptune_fuzz_target(scenario SOURCES scenario_fuzz.cc LIBS hoptune_sim)
hoptune_fuzz_target(state_file SOURCES state_file_fuzz.cc LIBS hoptune_sim)
hoptune_fuzz_target(study SOURCES study_fuzz.cc LIBS hoptune_optimize)
