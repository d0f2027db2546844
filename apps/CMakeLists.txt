add_executable(hoptune
  hoptune/main.cc
  hoptune/cli_range.cc
  hoptune/simulate_command.cc
  hoptune/export_command.cc
  hoptune/actuator_command.cc
  hoptune/bench_command.cc
  hoptune/sweep_command.cc
  hoptune/poincare_command.cc
  hoptune/study_command.cc
  hoptune/check_command.cc
  hoptune/compare_command.cc
  hoptune/params_command.cc
)
hoptune_target_defaults(hoptune)
target_include_directories(hoptune PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hoptune PRIVATE hoptune_optimize hoptune_sim CLI11::CLI11 OpenMP::OpenMP_CXX)
target_compile_definitions(hoptune PRIVATE HOPTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HOPTUNE_VERSION="${PROJECT_VERSION}")

# hoptune-controller: the lean robot-side binary. It links hoptune_robot
# only (and through it yaml-cpp): no Simbody, NLopt, Ipopt, pagmo, TBB or
# OpenMP.
add_executable(hoptune-controller
  hoptune_controller/main.cc
  hoptune_controller/allocation_counter.h
  hoptune_controller/allocation_counter.cc)
hoptune_target_defaults(hoptune-controller)
target_include_directories(hoptune-controller PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hoptune-controller PRIVATE hoptune_robot)
# The robot limits file hoptune-controller reads without --limits
# (src/robot/robot_limits.h): where cmake/HoptuneInstall.cmake installs
# config/kenken_robot_limits.yaml, /etc/hoptune/robot_limits.yaml for the
# prefix /usr of a Debian package.
include(GNUInstallDirs)
set(HOPTUNE_ROBOT_LIMITS_FILE "${CMAKE_INSTALL_FULL_SYSCONFDIR}/hoptune/robot_limits.yaml"
  CACHE FILEPATH "Robot limits file hoptune-controller reads when --limits is not given")
target_compile_definitions(hoptune-controller PRIVATE
  HOPTUNE_ROBOT_LIMITS_FILE="${HOPTUNE_ROBOT_LIMITS_FILE}")
