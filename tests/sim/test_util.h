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

/// True when HOPTUNE_RUN_BLOCKED is set: run the tests that are skipped
/// because of a known bug in src/sim, to check a fix.
inline bool runBlockedTests() { return std::getenv("HOPTUNE_RUN_BLOCKED") != nullptr; }

}  // namespace hoptune::sim::test

/// Skips the current test because of a known, reported bug in src/sim,
/// unless HOPTUNE_RUN_BLOCKED is set. Remove the line once the bug is fixed.
#define HOPTUNE_BLOCKED_BY_BUG(why)                                          \
  do {                                                                       \
    if (!::hoptune::sim::test::runBlockedTests())                            \
      GTEST_SKIP() << "blocked by bug: " << why                              \
                   << " (set HOPTUNE_RUN_BLOCKED=1 to run it)";              \
  } while (0)
