#pragma once
/// @file
/// Small helpers shared by the simulator tests: where the source tree is, and
/// unique scratch file names (several builds of the project may run their
/// tests at the same time on one machine, so names carry the process id).

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace hoptune::sim::test {

/// The repository root: HOPTUNE_SOURCE_DIR, set by tests/CMakeLists.txt.
inline std::string sourceDir() {
  const char* dir = std::getenv("HOPTUNE_SOURCE_DIR");
  return dir != nullptr ? dir : ".";
}

/// A scratch path unique to this process.
inline std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "hoptune_sim_test_" + std::to_string(::getpid()) + "_" + name;
}

/// Writes `text` to a scratch file and returns its path.
inline std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = tempPath(name);
  std::ofstream(path) << text;
  return path;
}


}  // namespace hoptune::sim::test

