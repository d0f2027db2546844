#pragma once
/// @file
/// The hardware parameter file: what `hoptune export` writes and what the
/// robot's controller binary (`hoptune-controller`) loads. It carries a
/// parameter set from a study to the robot together with everything needed
/// to trust it:
///
///   schema_version: 1                      # kHardwareSchemaVersion
///   robot_model: "kenken"                  # kRobotModel
///   model_file: "studies/models/kenken.yaml"
///   model_hash: "<16 hex digits>"          # sim::modelHash of that file
///   source_study: "<study name or parameter file>"
///   git_revision: "<git describe of the tree that exported it>"
///   limits:                                # hardware_limits.h, file order
///     current_max: {value: 0.01, unit: "A"}
///     ...
///   params:                                # fsm_params.h, file order
///     k_p: {value: 0.01149, unit: "A/rad"}
///     ...
///   checksum: "fnv1a64:<16 hex digits>"
///
/// Rules, all checked on load:
///  - schema_version is checked first and must equal kHardwareSchemaVersion:
///    an older file is stale (re-export it), a newer one unknown.
///  - The checksum line is the last line. Its value is FNV-1a 64
///    (checksum.h) of every byte of the file before that line, comments
///    included, so any edit, truncation or corruption is refused.
///  - Every key above is required; unknown and duplicate keys are refused.
///    Each limit and parameter is a map {value, unit}; the unit must be the
///    one of kHardwareLimitFields / kFsmParamFields, and the value a plain
///    number written in the shortest form that reads back to the same double
///    (exact_number.h), so that load(write(p)) == p bit for bit.
///  - robot_model must be kRobotModel.
///  - The parameters must pass validateForHardware() with the file's limits.
/// The file is read by the strict reader of every input file
/// (common/yaml_reader.h: size cap, one document, plain string keys, one
/// number grammar). Every refusal throws HardwareFileError naming the file,
/// the key, the value and what was expected.

#include <string>
#include <string_view>

#include "controller/fsm_params.h"
#include "robot/hardware_limits.h"

namespace hoptune::robot {

/// The schema this code writes and reads. Bump it whenever the layout or the
/// meaning of a field changes.
inline constexpr int kHardwareSchemaVersion = 1;
/// The robot the FSM controller of src/controller is written for.
inline constexpr const char* kRobotModel = "kenken";

/// Everything a hardware parameter file holds, except the checksum.
struct HardwareParams {
  int schema_version = kHardwareSchemaVersion;
  std::string robot_model = kRobotModel;
  std::string model_file;    ///< Model file the tuning used.
  std::string model_hash;    ///< Hash of that model (sim::modelHash).
  std::string source_study;  ///< Study name, or the parameter file exported.
  std::string git_revision;  ///< Revision of the tree that exported the file.
  HardwareLimits limits;
  controller::FsmParams params;
};

/// A hardware parameter file that must not be used.
class HardwareFileError : public controller::ParamError {
 public:
  using controller::ParamError::ParamError;
};

/// The checksum value of a file whose content before the checksum line is
/// `body`: "fnv1a64:" followed by 16 lowercase hex digits.
std::string hardwareChecksum(std::string_view body);

/// The complete file text, checksum line included. Validates first
/// (validateForHardware, and metadata strings that are non-empty and free
/// of control characters), so no unsafe set can be written; throws
/// HardwareFileError naming the field.
std::string hardwareParamsToText(const HardwareParams& hardware);

/// Parses and checks a file's text; `source` names it in messages.
HardwareParams hardwareParamsFromText(std::string_view text, const std::string& source);

/// Reads and checks a file. Throws HardwareFileError.
HardwareParams readHardwareParams(const std::string& path);

}  // namespace hoptune::robot
