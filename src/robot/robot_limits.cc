#include "robot/robot_limits.h"

#include <cmath>

#include "common/exact_number.h"
#include "common/yaml_reader.h"

namespace hoptune::robot {
namespace {

// The limit `field` of `limits`: a plain finite number in the record's range.
double readLimit(common::YamlMap& limits, const HardwareLimitField& field) {
  const std::string range = common::rangeText(field, common::formatExact);
  const std::string key = limits.full(field.key);
  if (!limits.has(field.key)) limits.fail(key, "is missing (valid range " + range + ")");
  const YAML::Node node = limits.child(field.key);
  double value = 0.0;
  if (!common::plainNumber(node, value) || !std::isfinite(value)) {
    limits.fail(key, "= '" + (node.IsScalar() ? node.Scalar() : std::string("<not a scalar>")) +
                         "' is not a finite number (valid range " + range + ")");
  }
  if (!common::inRange(field, value)) {
    limits.fail(key, "= " + node.Scalar() + " is outside the valid range " + range);
  }
  return value;
}

// `key` must hold exactly `expected`.
void requireText(common::YamlMap& root, const char* key, const std::string& expected,
                 const std::string& why) {
  const std::string value = root.text(key, "", true);
  if (value != expected) {
    root.fail(key, "= '" + value + "', expected '" + expected + "' (" + why + ")");
  }
}

HardwareLimits parse(const std::string& text, const std::string& source) {
  common::YamlMap root(common::parseYamlMap(text, source), source);
  requireText(root, "format", kRobotLimitsFormat, "a robot limits file of this version");
  requireText(root, "robot_model", kRobotModel, "the robot this controller is written for");
  if (!root.has("limits")) root.fail("limits", "is missing");
  common::YamlMap section = root.map("limits");
  HardwareLimits limits;
  for (const HardwareLimitField& field : kHardwareLimitFields) {
    limits.*(field.member) = readLimit(section, field);
  }
  section.finish();
  root.finish();
  return limits;
}

}  // namespace

std::string robotLimitsToText(const HardwareLimits& limits, const std::string& origin) {
  try {
    validateLimits(limits, "robot limits");
  } catch (const controller::ParamError& e) {
    throw RobotLimitsError(e.what());
  }
  std::string text =
      "# The robot's own limits (src/robot/robot_limits.h): hoptune-controller --limits\n"
      "# checks every hardware parameter file against them. Install on the robot\n"
      "# root-owned; see the threat model in docs/robot_protocol.md.\n"
      "# " + origin + "\n";
  text += std::string("format: ") + kRobotLimitsFormat + "\n";
  text += std::string("robot_model: ") + kRobotModel + "\n";
  text += "limits:\n";
  for (const HardwareLimitField& field : kHardwareLimitFields) {
    text += std::string("  ") + field.key + ": " + common::formatExact(limits.*(field.member)) +
            "  # " + field.unit + "\n";
  }
  return text;
}

HardwareLimits robotLimitsFromText(const std::string& text, const std::string& source) {
  HardwareLimits limits;
  try {
    limits = parse(text, source);
  } catch (const common::InputError& e) {
    throw RobotLimitsError(e.what());
  }
  try {
    validateLimits(limits, source);
  } catch (const controller::ParamError& e) {
    throw RobotLimitsError(e.what());
  }
  return limits;
}

HardwareLimits readRobotLimits(const std::string& path) {
  std::string text;
  try {
    text = common::readInputFile(path);
  } catch (const common::InputError& e) {
    throw RobotLimitsError(e.what());
  }
  return robotLimitsFromText(text, path);
}

HardwareLimits limitsOnRobot(const HardwareParams& hardware, const std::string& params_source,
                             const HardwareLimits& robot, const std::string& robot_source) {
  validateForHardware(hardware.params, robot, params_source + " with the robot limits of " +
                                                  robot_source);
  return stricterLimits(hardware.limits, params_source, robot, robot_source);
}

}  // namespace hoptune::robot
