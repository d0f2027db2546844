cmake_minimum_required(VERSION 3.22)
project(hoptune VERSION 0.1.0 LANGUAGES CXX)

option(HOPTUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HOPTUNE_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# NDEBUG follows the Simbody library found (simbody#701, see
# cmake/HoptuneFlags.cmake); .ci/build.sh points Simbody_DIR at the Release
# build that .ci/simbody.sh caches outside the checkout.
include(cmake/HoptuneFlags.cmake)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(yaml-cpp REQUIRED)
find_package(Simbody REQUIRED)
hoptune_simbody_flags()
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)

add_subdirectory(src/common)
add_subdirectory(src/controller)
add_subdirectory(src/robot)
add_subdirectory(src/sim)
add_subdirectory(src/poincare)
add_subdirectory(src/optimize)
add_subdirectory(apps)

if(HOPTUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
include(cmake/HoptuneInstall.cmake)
