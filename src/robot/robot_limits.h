#pragma once
/// @file
/// The robot limits file: the robot's own copy of its HardwareLimits, kept
/// on the robot's computer (root-owned, e.g. /etc/hoptune/robot_limits.yaml)
/// and read by `hoptune-controller --limits`. A hardware parameter file
/// (hardware_params.h) comes from the tuning machine and can be edited and
/// resealed on the way; its own `limits:` section is therefore only trusted
/// where it is at least as strict as this file (stricterLimits(), the
/// threat model in docs/robot_protocol.md).
///
///   # comment lines
///   format: hoptune-robot-limits-1         # kRobotLimitsFormat
///   robot_model: kenken                    # kRobotModel
///   limits:                                # kHardwareLimitFields, file order
///     current_max: 0.01
///     ...
///
/// Rules, all checked on load, through the strict reader (yaml_reader.h):
///  - format must be kRobotLimitsFormat and robot_model kRobotModel;
///  - every key of kHardwareLimitFields is required under limits, each a
///    plain finite number in its record's range; unknown and duplicate keys
///    are refused, at the top level and under limits;
///  - the set must pass validateLimits() (each min below its max, the
///    cut-off below the Nyquist frequency).
/// Every refusal throws RobotLimitsError naming the file, the key, the value
/// and the valid range.
///
/// Kenken's file is config/kenken_robot_limits.yaml, written from the model
/// by `hoptune export --robot-limits` (sim/hardware_export.h).

#include <string>
#include <string_view>

#include "robot/hardware_limits.h"
#include "robot/hardware_params.h"

namespace hoptune::robot {

/// The value of the `format` key this code writes and reads.
inline constexpr const char* kRobotLimitsFormat = "hoptune-robot-limits-1";

/// A robot limits file that must not be used.
class RobotLimitsError : public controller::ParamError {
 public:
  using controller::ParamError::ParamError;
};

/// The file text: a comment naming `origin` (where the values came from),
/// format, robot_model and every limit in file order in formatExact's
/// round-trip form. Validates first (validateLimits); throws
/// RobotLimitsError.
std::string robotLimitsToText(const HardwareLimits& limits, const std::string& origin);

/// Parses and checks a file's text; `source` names it in messages.
HardwareLimits robotLimitsFromText(const std::string& text, const std::string& source);

/// Reads and checks the file at `path`. Throws RobotLimitsError.
HardwareLimits readRobotLimits(const std::string& path);

/// The limits a loaded hardware file `hardware` (read from `params_source`)
/// runs with on a robot whose limits file `robot_source` holds `robot`:
/// its parameters must pass validateForHardware() with the robot's limits,
/// and its own section must be nowhere weaker; the result is
/// stricterLimits(). Throws controller::ParamError naming the file and the
/// field.
HardwareLimits limitsOnRobot(const HardwareParams& hardware, const std::string& params_source,
                             const HardwareLimits& robot, const std::string& robot_source);

}  // namespace hoptune::robot
