# A project outside hoptune that uses the installed CMake package, as a user
# would (tests/install/install_consumer_test.cmake builds and runs it).
cmake_minimum_required(VERSION 3.22)
project(hoptune_consumer LANGUAGES CXX)

find_package(hoptune 0.1 REQUIRED)

add_executable(hoptune_consumer main.cc)
target_compile_features(hoptune_consumer PRIVATE cxx_std_17)
target_link_libraries(hoptune_consumer PRIVATE
  hoptune::controller hoptune::poincare hoptune::sim hoptune::search hoptune::optimize)
