#include "sim/gait_library.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "common/exact_number.h"
#include "sim/hardware_export.h"

namespace hoptune::sim {
namespace {

namespace fs = std::filesystem;

std::string resolved(const PathResolver& resolve, const std::string& path) {
  return resolve ? resolve(path) : path;
}

/// The v_<speed> folders of `dir` that hold a best_params.yaml, sorted by name.
std::vector<std::string> speedFolders(const std::string& dir, const PathResolver& resolve) {
  std::vector<std::string> have;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(resolved(resolve, dir), ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && name.rfind("v_", 0) == 0 && fs::exists(e.path() / "best_params.yaml"))
      have.push_back(name);
  }
  std::sort(have.begin(), have.end());
  return have;
}

std::string folderList(const std::vector<std::string>& have) {
  std::string list;
  for (const auto& h : have) list += (list.empty() ? "" : ", ") + h;
  return list.empty() ? std::string("none (not a gait library's results folder)") : list;
}

}  // namespace

std::string libraryFolderName(double speed) {
  char name[32];
  std::snprintf(name, sizeof name, "v_%.2f", speed);
  return name;
}

std::string libraryParamsFile(const std::string& dir, double speed, const std::string& flag,
                              const PathResolver& resolve) {
  const std::string name = libraryFolderName(speed);
  const std::string path = dir + "/" + name + "/best_params.yaml";
  if (fs::exists(resolved(resolve, path))) return path;
  throw std::runtime_error(flag + " " + dir + " has no tuned set for --speeds " + name.substr(2) +
                           " m/s (" + path + " is missing); its speeds: " +
                           folderList(speedFolders(dir, resolve)));
}

GaitLibraryFiles loadGaitLibrary(const std::string& dir, const std::string& flag,
                                 const PathResolver& resolve) {
  GaitLibraryFiles out;
  out.dir = dir;
  const std::vector<std::string> folders = speedFolders(dir, resolve);
  if (folders.empty())
    throw std::runtime_error(flag + " " + dir + ": no v_<speed>/best_params.yaml; its speeds: " +
                             folderList(folders));
  struct Entry {
    double speed;
    std::string name, file;
    controller::FsmParams params;
  };
  std::vector<Entry> entries;
  for (const std::string& name : folders) {
    Entry e;
    e.name = name;
    e.file = dir + "/" + name + "/best_params.yaml";
    if (!common::parseExact(name.substr(2), e.speed) || !std::isfinite(e.speed))
      throw std::runtime_error(flag + " " + dir + ": folder " + name +
                               " is not v_<speed> with a decimal speed in m/s");
    e.params = controller::readFsmParams(resolved(resolve, e.file));
    if (std::abs(e.params.xdot_d - e.speed) > 1e-9)
      throw std::runtime_error(flag + " " + e.file + ": key 'xdot_d' = " +
                               common::formatExactG(e.params.xdot_d) +
                               " is not its folder's speed " + common::formatExactG(e.speed) +
                               " m/s");
    entries.push_back(std::move(e));
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.speed < b.speed; });
  for (const Entry& e : entries) {
    out.files.push_back(e.file);
    out.library.speeds.push_back(e.speed);
    out.library.sets.push_back(e.params);
    out.library.names.push_back(e.name);
  }
  controller::validateGaitLibrary(out.library, flag + " " + dir);
  const std::string info = dir + "/study_info.json";
  if (fs::exists(resolved(resolve, info))) {
    const StudyInfo tuned = readStudyInfo(resolved(resolve, info));
    out.model_file = tuned.model_file;
    out.model_hash = tuned.model_hash;
  }
  return out;
}

std::string libraryModelWarning(const std::string& dir, const ModelParams& model,
                                const std::string& model_file, const PathResolver& resolve) {
  const std::string info = dir + "/study_info.json";
  if (dir.empty() || !fs::exists(resolved(resolve, info))) return "";
  const StudyInfo tuned = readStudyInfo(resolved(resolve, info));
  const std::string now = modelHash(model);
  if (tuned.model_hash == now) return "";
  return "warning: the library was tuned on " + tuned.model_file + " (model hash " +
         tuned.model_hash + "), and these runs use --model " + model_file + " (hash " + now + ")";
}

}  // namespace hoptune::sim
