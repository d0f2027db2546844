# Tests of cmake/HoptuneInstall.cmake (docs/install.md), suites named
# install.* for `ctest -R install`:
#  - install.prefix installs the build tree into build/install-test (the
#    fixture of the next two);
#  - install.consumer configures, builds and runs consumer/, a project that
#    uses the installed CMake package the way a user would;
#  - install.consumer_refuses_mismatched_simbody: the package refuses a Simbody
#    built with the other NDEBUG (simbody#701) when it configures;
#  - install.controller_deb builds the hoptune-controller .deb and checks its
#    contents, its Depends and that the binary it holds runs;
#  - install.architecture_graph: docs/architecture.svg still shows the
#    target graph CMake has now (tools/target_graph.py).
# The scripts get the build's settings from one generated file.
set(_settings ${CMAKE_CURRENT_BINARY_DIR}/install_test_settings.cmake)
file(CONFIGURE OUTPUT ${_settings} @ONLY CONTENT [==[
set(BUILD_DIR [[@CMAKE_BINARY_DIR@]])
set(SOURCE_DIR [[@PROJECT_SOURCE_DIR@]])
set(PREFIX [[@CMAKE_BINARY_DIR@/install-test]])
set(WORK_DIR [[@CMAKE_CURRENT_BINARY_DIR@]])
set(CXX_COMPILER [[@CMAKE_CXX_COMPILER@]])
set(CXX_LAUNCHER [[@CMAKE_CXX_COMPILER_LAUNCHER@]])
set(SIMBODY_DIR [[@Simbody_DIR@]])
set(LIBRARY_ARCHITECTURE [[@CMAKE_LIBRARY_ARCHITECTURE@]])
set(CPACK_CONFIG [[@CMAKE_BINARY_DIR@/CPackConfig.cmake]])
]==])

add_test(NAME install.prefix
  COMMAND ${CMAKE_COMMAND} -DSETTINGS=${_settings} -DSTEP=install
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.cmake)
set_tests_properties(install.prefix PROPERTIES FIXTURES_SETUP hoptune_install_prefix)

add_test(NAME install.consumer
  COMMAND ${CMAKE_COMMAND} -DSETTINGS=${_settings} -DSTEP=consumer
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.cmake)
set_tests_properties(install.consumer PROPERTIES FIXTURES_REQUIRED hoptune_install_prefix)

# Debian's libsimbody (no NDEBUG) offered to a hoptune built for the Release
# Simbody of .ci/simbody.sh (NDEBUG); skipped when hoptune was built against
# Debian's (then no Simbody of the other kind is known).
add_test(NAME install.consumer_refuses_mismatched_simbody
  COMMAND ${CMAKE_COMMAND} -DSETTINGS=${_settings} -DSTEP=mismatch
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.cmake)
set_tests_properties(install.consumer_refuses_mismatched_simbody PROPERTIES
  FIXTURES_REQUIRED hoptune_install_prefix
  SKIP_REGULAR_EXPRESSION "no Simbody of the other kind")

add_test(NAME install.controller_deb
  COMMAND ${CMAKE_COMMAND} -DSETTINGS=${_settings}
          -DHOPTUNE_BINARY=$<TARGET_FILE:hoptune>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/controller_deb_test.cmake)

find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME install.architecture_graph
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/target_graph.py
            --build ${CMAKE_BINARY_DIR} --cmake ${CMAKE_COMMAND}
            --check ${PROJECT_SOURCE_DIR}/docs/architecture.svg)
endif()
