cmake_minimum_required(VERSION 3.22)
project(hoptune VERSION 0.1.0 LANGUAGES CXX)

option(HOPTUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HOPTUNE_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
# HOPTUNE_PYTHON (AUTO, ON, OFF): the Python module, cmake/HoptunePython.cmake.
option(HOPTUNE_FUZZ
       "Build only the libFuzzer targets of fuzz/ (clang; every library instrumented, no apps or tests)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# NDEBUG follows the Simbody library found (simbody#701, see
# cmake/HoptuneFlags.cmake); .ci/build.sh points Simbody_DIR at the Release
# build that .ci/simbody.sh caches outside the checkout.
include(cmake/HoptuneFlags.cmake)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(HOPTUNE_FUZZ)
  # libFuzzer and its sanitizers (tools/fuzz.sh): coverage, ASan and UBSan
  # (UB aborts) in every hoptune object; fuzz/ links -fsanitize=fuzzer.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HOPTUNE_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(yaml-cpp REQUIRED)
find_package(Simbody REQUIRED)
hoptune_simbody_flags()
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
# HOPTUNE_MPI (AUTO, ON, OFF): mpirun -np N hoptune ... (docs/cluster.md).
include(cmake/HoptuneMPI.cmake)

add_subdirectory(src/common)
add_subdirectory(src/parallel)
add_subdirectory(src/controller)
add_subdirectory(src/robot)
add_subdirectory(src/sim)
add_subdirectory(src/poincare)
add_subdirectory(src/optimize)

if(HOPTUNE_FUZZ)
  # src/sim/build_info.cc casts a member function pointer to const void*
  # (for dladdr), which gcc allows and clang refuses. Only the apps use it
  # (--version, bench), and the fuzz build has no apps: leave it out.
  get_target_property(sim_sources hoptune_sim SOURCES)
  list(REMOVE_ITEM sim_sources build_info.cc)
  set_property(TARGET hoptune_sim PROPERTY SOURCES ${sim_sources})
  add_subdirectory(fuzz)
  return()
endif()

add_subdirectory(apps)

# The Python module `import hoptune` (python/, docs/python.md).
include(cmake/HoptunePython.cmake)
if(HOPTUNE_PYTHON_BUILT)
  add_subdirectory(python)
endif()

if(HOPTUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
include(cmake/HoptuneInstall.cmake)
