find_package(GTest REQUIRED)
include(GoogleTest)

# Test executables of one unit each that link exactly hoptune_sim, or
# hoptune_optimize (directly or through its validation library), reuse the
# precompiled header of a holder target with the same link interface, so
# Simbody, Eigen, json and GoogleTest are parsed once per group instead of
# once per test (cmake/HoptuneFlags.cmake). Other tests compile as before.
if(HOPTUNE_PCH)
  foreach(group sim optimize)
    add_library(hoptune_test_pch_${group} STATIC pch_holder.cc)
    hoptune_target_defaults(hoptune_test_pch_${group})
    target_link_libraries(hoptune_test_pch_${group} PRIVATE hoptune_${group} GTest::gtest)
  endforeach()
  hoptune_precompile(hoptune_test_pch_sim <Simbody.h> <nlohmann/json.hpp> <gtest/gtest.h>)
  hoptune_precompile(hoptune_test_pch_optimize <Simbody.h> <Eigen/Dense> <nlohmann/json.hpp>
                     <gtest/gtest.h>)
endif()

# hoptune_add_test(<name> SOURCES <files...> LIBS <targets...>)
# One GoogleTest executable registered with CTest. Every test of the project is
# listed explicitly through this helper.
function(hoptune_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  hoptune_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  if(HOPTUNE_PCH)
    if(ARG_LIBS STREQUAL "hoptune_sim")
      target_precompile_headers(${name} REUSE_FROM hoptune_test_pch_sim)
    elseif(ARG_LIBS STREQUAL "hoptune_optimize" OR ARG_LIBS STREQUAL "hoptune_optimize_validation")
      target_precompile_headers(${name} REUSE_FROM hoptune_test_pch_optimize)
    endif()
  endif()
  gtest_discover_tests(${name}
    TEST_PREFIX "${name}."
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES ENVIRONMENT "HOPTUNE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(controller)
add_subdirectory(sim)
add_subdirectory(optimize)
add_subdirectory(apps)
add_subdirectory(results)
