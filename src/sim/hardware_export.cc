#include "sim/hardware_export.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/exact_number.h"
#include "controller/four_bar.h"
#include "common/atomic_file.h"
#include "robot/robot_limits.h"

namespace hoptune::sim {
namespace {

std::string resolved(const ExportRequest& request, const std::string& path) {
  return request.resolve ? request.resolve(path) : path;
}

}  // namespace

StudyInfo readStudyInfo(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ExportError(path + ": cannot open the study info");
  nlohmann::json json;
  try {
    in >> json;
  } catch (const nlohmann::json::exception& e) {
    throw ExportError(path + ": not valid JSON: " + e.what());
  }
  if (!json.is_object()) throw ExportError(path + ": expected a JSON object");
  auto text = [&](const char* key) {
    if (!json.contains(key)) throw ExportError(path + ": missing key '" + key + "'");
    const nlohmann::json& value = json.at(key);
    if (!value.is_string() || value.get<std::string>().empty()) {
      throw ExportError(path + ": key '" + key + "': value " + value.dump() +
                        " is not a non-empty string");
    }
    return value.get<std::string>();
  };
  StudyInfo info;
  info.study = text("study");
  info.git_revision = text("git_revision");
  info.model_file = text("model_file");
  info.model_hash = text("model_hash");
  return info;
}

robot::HardwareLimits hardwareLimitsFromModel(const ModelParams& model) {
  robot::HardwareLimits limits;
  const LegParams& leg = model.leg;
  limits.current_max = model.hydraulics.rated_current;
  limits.hip_min = leg.hip_min;
  limits.hip_max = leg.hip_max;
  limits.knee_min = leg.knee_min;
  limits.knee_max = leg.knee_max;
  limits.ankle_min = leg.ankle_min;
  limits.ankle_max = leg.ankle_max;
  // r = l √(5 + 4 cos q2) of the ideal four-bar at the two knee stops.
  const double l = leg.thigh.length;
  const double r_a = controller::idealForwardKinematics({0.0, leg.knee_min}, l).r;
  const double r_b = controller::idealForwardKinematics({0.0, leg.knee_max}, l).r;
  limits.leg_length_min = std::min(r_a, r_b);
  limits.leg_length_max = std::max(r_a, r_b);
  return limits;
}

robot::HardwareParams prepareExport(const ExportRequest& request) {
  namespace fs = std::filesystem;
  const bool from_study = !request.study_dir.empty();
  if (from_study == !request.params_file.empty()) {
    throw ExportError(
        "export: give exactly one of a parameter file (--params) or a study "
        "folder (--study)");
  }
  robot::HardwareParams hw;
  std::string params_path, model_file = request.model_file;
  std::optional<std::string> recorded_hash;
  std::string info_path;
  if (from_study) {
    const fs::path dir = resolved(request, request.study_dir);
    params_path = (dir / "best_params.yaml").string();
    info_path = (dir / "study_info.json").string();
    if (fs::exists(info_path)) {
      const StudyInfo info = readStudyInfo(info_path);
      hw.source_study = info.study;
      hw.git_revision = info.git_revision;
      if (model_file.empty()) model_file = info.model_file;
      recorded_hash = info.model_hash;
    } else {
      if (model_file.empty()) {
        throw ExportError(info_path +
                          ": missing, so the model the study used is unknown; give "
                          "it with --model FILE");
      }
      hw.source_study = fs::path(request.study_dir).lexically_normal().filename().string();
      if (hw.source_study.empty()) hw.source_study = request.study_dir;
      hw.git_revision = request.git_revision;
    }
  } else {
    params_path = resolved(request, request.params_file);
    hw.source_study = request.params_file;
    hw.git_revision = request.git_revision;
  }
  if (model_file.empty()) model_file = kDefaultModelFile;
  if (hw.git_revision.empty()) hw.git_revision = "unknown";

  if (from_study && !fs::exists(params_path)) {
    // A study over several speeds keeps one best set per speed folder.
    std::string folders;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(fs::path(params_path).parent_path(), ec)) {
      if (fs::exists(entry.path() / "best_params.yaml")) {
        folders += (folders.empty() ? "" : ", ") + entry.path().string();
      }
    }
    throw ExportError(params_path + ": missing" +
                      (folders.empty() ? std::string(" (is this a study result folder?)")
                                       : "; a study over several speeds has one per speed: "
                                         "export one of " +
                                             folders));
  }
  controller::FsmParams params = controller::readFsmParams(params_path);
  if (request.speed && from_study && *request.speed != params.xdot_d && !request.retarget) {
    std::string hint;
    const fs::path library = fs::path(resolved(request, request.study_dir)).parent_path();
    char folder[32];
    std::snprintf(folder, sizeof folder, "v_%.2f", *request.speed);
    if (fs::exists(library / folder / "best_params.yaml"))
      hint = "export the library's set for it, " + (library / folder).string() + ", or ";
    throw ExportError(params_path + ": key 'xdot_d': this set was tuned for " +
                      common::formatExactG(params.xdot_d) + " m/s, not --speed " +
                      common::formatExactG(*request.speed) + " m/s; " + hint +
                      "give --retarget to export it for another speed anyway");
  }
  if (request.speed) {
    params.xdot_d = *request.speed;
    controller::validate(params, params_path + " with --speed");
  }
  const std::string model_path = resolved(request, model_file);
  const ModelParams model = loadModelParams(model_path);
  hw.model_file = model_file;
  hw.model_hash = modelHash(model);
  if (recorded_hash && *recorded_hash != hw.model_hash) {
    throw ExportError(info_path + ": key 'model_hash': the study was tuned on a model hashing to " +
                      *recorded_hash + ", but " + model_path + " now hashes to " + hw.model_hash +
                      " (the model changed since the study: rerun it or give the model it used)");
  }
  // The controller's kinematics must be the robot's.
  for (const double length :
       {model.leg.thigh.length, model.leg.shank.length, model.leg.foot.length}) {
    if (std::abs(length - params.link_length) > 1e-9) {
      throw ExportError(params_path + ": field 'link_length': value " +
                        common::formatExact(params.link_length) +
                        " m differs from the link lengths of " + model_path + " (thigh " +
                        common::formatExact(model.leg.thigh.length) + ", shank " +
                        common::formatExact(model.leg.shank.length) + ", foot " +
                        common::formatExact(model.leg.foot.length) + " m)");
    }
  }
  hw.limits = hardwareLimitsFromModel(model);
  hw.params = params;
  // Validate the set against the hardware (throws naming the field).
  robot::validateForHardware(hw.params, hw.limits, params_path);
  return hw;
}

robot::HardwareParams exportHardwareParams(const ExportRequest& request,
                                                const std::string& out) {
  const robot::HardwareParams hw = prepareExport(request);
  // The text is complete before the file is opened; the rename makes it
  // appear whole or not at all.
  const std::string text = robot::hardwareParamsToText(hw);
  common::writeFileAtomic(out, text);
  return hw;
}

std::string robotLimitsText(const std::string& model_file,
                            const std::function<std::string(const std::string&)>& resolve) {
  const ModelParams model = loadModelParams(resolve ? resolve(model_file) : model_file);
  return robot::robotLimitsToText(
      hardwareLimitsFromModel(model),
      "Written by `hoptune export --robot-limits` from " + model_file + ".");
}

void exportRobotLimits(const std::string& model_file, const std::string& out,
                       const std::function<std::string(const std::string&)>& resolve) {
  const std::string text = robotLimitsText(model_file, resolve);
  common::writeFileAtomic(out, text);
}

}  // namespace hoptune::sim
