#pragma once
/// @file
/// `hoptune export`: from a study result or a parameter file to a hardware
/// parameter file (controller/hardware_params.h) for the robot.
///
/// Inputs, either
///  - a parameter file (readFsmParams) and a model file, or
///  - a study folder holding best_params.yaml and study_info.json, the
///    latter with at least {"study": name, "git_revision": sha,
///    "model_file": path, "model_hash": hex}: the result folder of a study
///    at one speed, or one speed folder of a study over several (see
///    docs/studies.md). If study_info.json is absent the model file must be
///    given.
/// The model file gives the robot's limits that the model is the source of
/// (hardwareLimitsFromModel) and its hash; with a study_info.json the hash
/// of the model file now must equal the hash the study recorded, so a set
/// is never exported against a model that changed since it was tuned.
///
/// Before anything is written, the set is checked with
/// robot::validateForHardware() and the model's link lengths must equal
/// the controller's link_length. Any refusal throws (ExportError,
/// controller::ParamError or sim::ModelParamError) naming the file, the
/// field, the value and the valid range; the output is written atomically
/// (atomic_file.h), so a refused or failed export leaves no file, not even
/// a partial one, and an existing file untouched.

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "robot/hardware_params.h"
#include "sim/model_params.h"

namespace hoptune::sim {

class ExportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The part of a study's study_info.json that an export needs.
struct StudyInfo {
  std::string study;
  std::string git_revision;
  std::string model_file;
  std::string model_hash;
};

/// Reads study_info.json; throws ExportError naming the file and the key.
StudyInfo readStudyInfo(const std::string& path);

/// The limits that come from the model (hardware_limits.h): the rated
/// current, the joint stops and the leg-length range of the knee stops;
/// every other limit keeps its default.
robot::HardwareLimits hardwareLimitsFromModel(const ModelParams& model);

struct ExportRequest {
  std::string params_file;      ///< A parameter YAML; or empty, with study_dir.
  std::string study_dir;        ///< A study folder; or empty, with params_file.
  std::string model_file;       ///< Empty: the study's, else kDefaultModelFile.
  std::string git_revision;     ///< Used when no study_info.json gives one.
  /// Overrides xdot_d [m/s]. A study's set was tuned for its own xdot_d:
  /// another speed is refused unless `retarget` (the set would run at a
  /// speed nobody tuned or analysed it for).
  std::optional<double> speed;
  bool retarget = false;
  /// Maps a relative data path to a readable one (the app's
  /// resolveDataPath); identity by default.
  std::function<std::string(const std::string&)> resolve;
};

inline constexpr const char* kDefaultModelFile = "studies/models/kenken.yaml";

/// Reads, checks and assembles everything; writes nothing.
robot::HardwareParams prepareExport(const ExportRequest& request);

/// prepareExport(), then the file text written atomically to `out`.
/// Returns what was written.
robot::HardwareParams exportHardwareParams(const ExportRequest& request,
                                                const std::string& out);

/// `hoptune export --robot-limits`: the text of the robot limits file
/// (robot/robot_limits.h) of the model `model_file` (read at
/// resolve(model_file)): hardwareLimitsFromModel(), with a comment naming
/// `model_file` as given. config/kenken_robot_limits.yaml is this text for
/// kDefaultModelFile.
std::string robotLimitsText(const std::string& model_file,
                            const std::function<std::string(const std::string&)>& resolve = {});

/// robotLimitsText(), written atomically to `out`.
void exportRobotLimits(const std::string& model_file, const std::string& out,
                       const std::function<std::string(const std::string&)>& resolve = {});

}  // namespace hoptune::sim
