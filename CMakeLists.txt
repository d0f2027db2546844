cmake_minimum_required(VERSION 3.22)
project(hoptune VERSION 0.1.0 LANGUAGES CXX)

option(HOPTUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HOPTUNE_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Debian's Simbody 3.7 was built without NDEBUG, and the layout of
# SimTK::CacheEntryInfo depends on it (simbody#701): code that includes
# Simbody and is compiled with -DNDEBUG segfaults in realizeTopology().
# Keep the optimisation level of each configuration and drop -DNDEBUG;
# Eigen's own assertions are switched off with EIGEN_NO_DEBUG instead.
include(cmake/HoptuneFlags.cmake)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(yaml-cpp REQUIRED)
find_package(Simbody REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)

add_subdirectory(src/controller)
add_subdirectory(src/sim)
add_subdirectory(src/optimize)
add_subdirectory(apps)

if(HOPTUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
