find_package(GTest REQUIRED)
include(GoogleTest)

# hoptune_add_test(<name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>])
# One GoogleTest executable registered with CTest. Every test of the project is
# listed explicitly through this helper.
function(hoptune_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  hoptune_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  set(properties ENVIRONMENT "HOPTUNE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(ARG_LABELS)
    list(APPEND properties LABELS "${ARG_LABELS}")
  endif()
  gtest_discover_tests(${name}
    TEST_PREFIX "${name}."
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES ${properties}
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(layering)
add_subdirectory(common)
add_subdirectory(controller)
add_subdirectory(robot)
add_subdirectory(sim)
add_subdirectory(poincare)
add_subdirectory(optimize)
add_subdirectory(apps)
add_subdirectory(mpi)
add_subdirectory(browser)
add_subdirectory(results)
add_subdirectory(install)
add_subdirectory(docs)
if(HOPTUNE_PYTHON_BUILT)
  add_subdirectory(python)
endif()
