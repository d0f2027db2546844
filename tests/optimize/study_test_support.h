#pragma once
/// @file
/// Test support shared by the study tests (study, evaluator, runner, check,
/// checkpoint, resume): data paths resolved against the source tree, scratch
/// folders, whole-file reads and writes, and the message of an expected
/// exception. Header-only; nothing here simulates.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

#ifndef HOPTUNE_TEST_SOURCE_DIR
#error "HOPTUNE_TEST_SOURCE_DIR must name the source tree (tests/optimize/CMakeLists.txt)"
#endif

namespace hoptune::optimize::testing {

/// The source tree: the environment's HOPTUNE_SOURCE_DIR (set by CTest),
/// else the tree the test was built from (a test run by hand).
inline std::string sourceDir() {
  const char* s = std::getenv("HOPTUNE_SOURCE_DIR");
  return s && *s ? std::string(s) : std::string(HOPTUNE_TEST_SOURCE_DIR);
}

/// Resolves a study's data path (model, start set) against the source tree,
/// as `hoptune` does, so that a test may change its working directory.
inline std::string resolveInSource(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(sourceDir()) / path).string();
}

inline std::function<std::string(const std::string&)> sourceResolver() {
  return [](const std::string& p) { return resolveInSource(p); };
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << text;
}

/// Runs `f`, which must throw `Error`; returns its message, or says what
/// happened instead ("<no exception>", "<not the expected error> ...").
template <class Error, class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<not the expected error> ") + e.what();
  }
  return "<no exception>";
}

/// A fresh scratch folder under the system temporary directory, removed
/// with everything in it when the object goes out of scope.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    std::string tmpl =
        (std::filesystem::temp_directory_path() / ("hoptune-" + tag + "-XXXXXX")).string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed for " + tmpl);
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;  // best effort
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// Runs the scope with the working directory set to `dir`: SimTK's CMA-ES
/// writes actparcmaes.par and errcmaes.err into the working directory, and
/// the tests must not leave them in (or race for them in) the source tree.
class WorkingDirectory {
 public:
  explicit WorkingDirectory(const std::string& dir) : previous_(std::filesystem::current_path()) {
    std::filesystem::current_path(dir);
  }
  ~WorkingDirectory() {
    std::error_code ec;
    std::filesystem::current_path(previous_, ec);
  }
  WorkingDirectory(const WorkingDirectory&) = delete;
  WorkingDirectory& operator=(const WorkingDirectory&) = delete;

 private:
  std::filesystem::path previous_;
};

}  // namespace hoptune::optimize::testing
