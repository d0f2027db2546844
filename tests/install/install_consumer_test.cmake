# The installed CMake package, used from outside the tree (tests/install/CMakeLists.txt).
#   cmake -DSETTINGS=<install_test_settings.cmake> -DSTEP=<step> -P install_consumer_test.cmake
# STEP
#   install    install the build tree into PREFIX (every component) and check
#              that the installed package files name no path of the source
#              or build tree (a BUILD_INTERFACE leak)
#   consumer   configure tests/install/consumer against PREFIX with
#              find_package(hoptune), build it in Debug (no -DNDEBUG from
#              CMake: the installed hoptune::sim must bring the right NDEBUG
#              itself, simbody#701) and run it
#   mismatch   configure it against a Simbody built with the other NDEBUG:
#              find_package(hoptune) must refuse
cmake_minimum_required(VERSION 3.22)
include(${SETTINGS})

function(run)
  cmake_parse_arguments(ARG "" "WHAT" "COMMAND" ${ARGN})
  execute_process(COMMAND ${ARG_COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${ARG_WHAT} failed (${rc})")
  endif()
endfunction()

set(consumer_source ${SOURCE_DIR}/tests/install/consumer)
set(consumer_build ${WORK_DIR}/consumer-build)
set(configure_args -S ${consumer_source} -DCMAKE_PREFIX_PATH=${PREFIX}
    -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
if(CXX_LAUNCHER)
  # Same compiler cache as the main build (.ci/build.sh), so a rerun is quick.
  # Passed in the environment, which CMake reads on the first configure: a
  # -D value with semicolons would not survive the argument lists here.
  set(ENV{CMAKE_CXX_COMPILER_LAUNCHER} "${CXX_LAUNCHER}")
endif()

if(STEP STREQUAL "install")
  file(REMOVE_RECURSE ${PREFIX})
  run(WHAT "cmake --install" COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})
  foreach(f lib/cmake/hoptune/hoptuneConfig.cmake lib/cmake/hoptune/hoptuneConfigVersion.cmake
            lib/cmake/hoptune/hoptuneTargets.cmake lib/libhoptune_controller.a
            include/hoptune/controller/fsm_controller.h include/hoptune/optimize/search/search.h
            bin/hoptune bin/hoptune-controller etc/hoptune/robot_limits.yaml)
    if(NOT EXISTS ${PREFIX}/${f})
      message(FATAL_ERROR "not installed: ${PREFIX}/${f}")
    endif()
  endforeach()
  file(GLOB package_files ${PREFIX}/lib/cmake/hoptune/*.cmake)
  foreach(f IN LISTS package_files)
    file(READ ${f} text)
    foreach(tree ${SOURCE_DIR} ${BUILD_DIR})
      string(FIND "${text}" "${tree}" at)
      if(NOT at EQUAL -1)
        message(FATAL_ERROR "${f} names the tree ${tree}: a path that only exists here")
      endif()
    endforeach()
  endforeach()
  message("installed into ${PREFIX}")

elseif(STEP STREQUAL "consumer")
  file(REMOVE_RECURSE ${consumer_build})
  run(WHAT "configuring the consumer"
      COMMAND ${CMAKE_COMMAND} ${configure_args} -B ${consumer_build} -DSimbody_DIR=${SIMBODY_DIR})
  run(WHAT "building the consumer" COMMAND ${CMAKE_COMMAND} --build ${consumer_build})
  run(WHAT "the consumer" COMMAND ${consumer_build}/hoptune_consumer)

elseif(STEP STREQUAL "mismatch")
  file(STRINGS ${PREFIX}/lib/cmake/hoptune/hoptuneConfig.cmake ndebug_line
       REGEX "^set\\(hoptune_SIMBODY_NDEBUG ")
  set(debian ${CMAKE_SYSROOT}/usr/lib/${LIBRARY_ARCHITECTURE}/cmake/simbody)
  if(NOT ndebug_line MATCHES "ON\\)$" OR NOT EXISTS ${debian}/SimbodyConfig.cmake)
    message("no Simbody of the other kind: hoptune was built against Debian's, or it is not installed")
    return()
  endif()
  set(mismatch_build ${WORK_DIR}/consumer-mismatch)
  file(REMOVE_RECURSE ${mismatch_build})
  execute_process(
    COMMAND ${CMAKE_COMMAND} ${configure_args} -B ${mismatch_build} -DSimbody_DIR=${debian}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  file(REMOVE_RECURSE ${mismatch_build})
  if(rc EQUAL 0)
    message(FATAL_ERROR "find_package(hoptune) accepted Debian's Simbody (no NDEBUG) for a hoptune built with NDEBUG")
  endif()
  if(NOT err MATCHES "simbody#701")
    message(FATAL_ERROR "configuring failed, but not with the NDEBUG refusal of hoptuneConfig.cmake")
  endif()
  message("find_package(hoptune) refused Debian's Simbody, as it must")

else()
  message(FATAL_ERROR "STEP must be install, consumer or mismatch, not '${STEP}'")
endif()
