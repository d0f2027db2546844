#include "robot/hardware_params.h"

#include <yaml-cpp/yaml.h>

#include <cstddef>

#include "common/checksum.h"
#include "common/exact_number.h"
#include "common/text.h"
#include "common/yaml_reader.h"

namespace hoptune::robot {
namespace {

constexpr std::string_view kChecksumKey = "checksum: ";
constexpr std::string_view kChecksumPrefix = "fnv1a64:";

const char* const kTopLevelKeys[] = {"schema_version", "robot_model",  "model_file",
                                     "model_hash",     "source_study", "git_revision",
                                     "limits",         "params",       "checksum"};

[[noreturn]] void refuse(const std::string& source, const std::string& what) {
  throw HardwareFileError(source + ": " + what);
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Sequence: return "a sequence";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

// Metadata strings: non-empty, no control characters (the file is line-based).
void checkMetadata(const std::string& key, const std::string& value, const std::string& source) {
  if (value.empty()) refuse(source, "key '" + key + "' is empty");
  for (const char c : value) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      refuse(source, "key '" + key + "' contains a control character");
    }
  }
}

// One {value, unit} entry of the limits or params section: the value a
// plain number in the range of its record, the unit the record's.
template <typename Field>
double readEntry(common::YamlMap& section, const Field& field) {
  const std::string name = section.full(field.key);
  if (!section.has(field.key)) {
    section.fail(name, std::string("is missing (expected {value: <number>, unit: \"") +
                           field.unit + "\"})");
  }
  if (!section.child(field.key).IsMap()) {
    section.fail(name, std::string("must be {value: <number>, unit: \"") + field.unit + "\"}");
  }
  common::YamlMap entry = section.map(field.key);
  const std::string unit = entry.text("unit", "", true);
  if (unit != field.unit) {
    entry.fail(entry.full("unit"), "= '" + unit + "', expected '" + field.unit +
                                       "' (a file from another schema?)");
  }
  if (!entry.has("value")) entry.fail(entry.full("value"), "is missing");
  const double value = common::readFieldNumber(entry.child("value"), section.source(), name,
                                               field.min, field.max, field.ends,
                                               common::rangeText(field, common::formatExact));
  entry.finish();
  return value;
}

// Reads the section `key` of `root` whose fields are given by `fields`.
template <typename Struct, typename Fields>
void readSection(common::YamlMap& root, const char* key, const Fields& fields, Struct& out) {
  if (!root.child(key).IsMap()) root.fail(key, "must be a map of {value, unit} entries");
  common::YamlMap section = root.map(key);
  for (const auto& field : fields) section.has(field.key);
  section.finish();
  for (const auto& field : fields) out.*(field.member) = readEntry(section, field);
}

// validateForHardware(), its refusal raised as a HardwareFileError.
void validateHardwareFile(const HardwareParams& hw, const std::string& source) {
  try {
    validateForHardware(hw.params, hw.limits, source);
  } catch (const HardwareFileError&) {
    throw;
  } catch (const controller::ParamError& e) {
    throw HardwareFileError(e.what());
  }
}

// Appends the section `section` whose fields are given by `fields`: one
// line `  key: {value: <exact number>, unit: "<unit>"}` per field.
template <typename Struct, typename Fields>
void writeSection(std::string& text, const char* section, const Fields& fields,
                  const Struct& values) {
  text += std::string(section) + ":\n";
  for (const auto& field : fields) {
    text += std::string("  ") + field.key +
            ": {value: " + common::formatExact(values.*(field.member)) +
            ", unit: " + common::yamlQuoted(field.unit) + "}\n";
  }
}

// A required metadata string of the top level.
std::string readString(common::YamlMap& root, const char* key) {
  const std::string value = root.text(key, "", true);
  checkMetadata(key, value, root.source());
  return value;
}

// Splits `text` into the body and the value of its final checksum line.
bool splitChecksum(std::string_view text, std::string_view& body, std::string_view& value) {
  std::string_view rest = text;
  if (!rest.empty() && rest.back() == '\n') rest.remove_suffix(1);
  const std::size_t line_start =
      rest.rfind('\n') == std::string_view::npos ? 0 : rest.rfind('\n') + 1;
  const std::string_view line = rest.substr(line_start);
  if (line.substr(0, kChecksumKey.size()) != kChecksumKey) return false;
  body = text.substr(0, line_start);
  value = line.substr(kChecksumKey.size());
  if (value.size() >= 2 && value.front() == '"' && value.back() == '"') {
    value = value.substr(1, value.size() - 2);
  }
  return true;
}

// schema_version, read first: it decides how the rest (checksum included)
// is read.
void checkSchemaVersion(common::YamlMap& root) {
  const std::string expected = std::to_string(kHardwareSchemaVersion);
  if (!root.has("schema_version")) root.fail("schema_version", "is missing (expected " + expected + ")");
  const YAML::Node node = root.child("schema_version");
  double version = 0.0;
  if (!common::plainNumber(node, version)) {
    root.fail("schema_version", "= " + describe(node) + " is not a number (expected " + expected + ")");
  }
  if (version != kHardwareSchemaVersion) {
    root.fail("schema_version",
              "= " + node.Scalar() + ", but this controller reads schema " + expected +
                  (version < kHardwareSchemaVersion
                       ? " (stale file: export the parameters again with hoptune export)"
                       : " (file from a newer hoptune: update the controller)"));
  }
}

// The checksum over every byte before the last line.
void checkChecksum(std::string_view text, const std::string& source) {
  std::string_view body, stated;
  if (!splitChecksum(text, body, stated)) {
    refuse(source, "key 'checksum' is missing: the last line must be checksum: \"fnv1a64:...\"");
  }
  const std::string expected = hardwareChecksum(body);
  if (stated != expected) {
    refuse(source, "key 'checksum' = '" + std::string(stated) +
                       "' does not match the content, which hashes to '" + expected +
                       "' (the file was edited or corrupted; export it again)");
  }
}

HardwareParams fromRoot(common::YamlMap root, std::string_view text, const std::string& source) {
  checkSchemaVersion(root);
  checkChecksum(text, source);
  for (const char* key : kTopLevelKeys) root.has(key);
  root.finish();
  root.text("checksum", "", true);  // present, and a string; checkChecksum read its value

  HardwareParams hw;
  hw.schema_version = kHardwareSchemaVersion;
  hw.robot_model = readString(root, "robot_model");
  if (hw.robot_model != kRobotModel) {
    root.fail("robot_model", "= '" + hw.robot_model + "', but this controller is for '" +
                                 kRobotModel + "'");
  }
  hw.model_file = readString(root, "model_file");
  hw.model_hash = readString(root, "model_hash");
  hw.source_study = readString(root, "source_study");
  hw.git_revision = readString(root, "git_revision");
  readSection(root, "limits", kHardwareLimitFields, hw.limits);
  readSection(root, "params", controller::kFsmParamFields, hw.params);
  validateHardwareFile(hw, source);
  return hw;
}

}  // namespace

std::string hardwareChecksum(std::string_view body) {
  return std::string(kChecksumPrefix) + common::toHex64(common::fnv1a64(body));
}

std::string hardwareParamsToText(const HardwareParams& hw) {
  const std::string source = "hardware parameters";
  if (hw.schema_version != kHardwareSchemaVersion) {
    refuse(source, "key 'schema_version' = " + std::to_string(hw.schema_version) +
                       ", this code writes " + std::to_string(kHardwareSchemaVersion));
  }
  checkMetadata("robot_model", hw.robot_model, source);
  if (hw.robot_model != kRobotModel) {
    refuse(source,
           "key 'robot_model' = '" + hw.robot_model + "', expected '" + kRobotModel + "'");
  }
  checkMetadata("model_file", hw.model_file, source);
  checkMetadata("model_hash", hw.model_hash, source);
  checkMetadata("source_study", hw.source_study, source);
  checkMetadata("git_revision", hw.git_revision, source);
  validateHardwareFile(hw, source);

  std::string text =
      "# hoptune hardware parameter file for the Kenken FSM controller\n"
      "# (src/controller/hardware_params.h), written by `hoptune export`.\n"
      "# Do not edit: the checksum on the last line covers every byte above it.\n"
      "# SI units; each value is the shortest decimal that reads back exactly.\n";
  text += "schema_version: " + std::to_string(kHardwareSchemaVersion) + "\n";
  text += "robot_model: " + common::yamlQuoted(hw.robot_model) + "\n";
  text += "model_file: " + common::yamlQuoted(hw.model_file) + "\n";
  text += "model_hash: " + common::yamlQuoted(hw.model_hash) + "\n";
  text += "source_study: " + common::yamlQuoted(hw.source_study) + "\n";
  text += "git_revision: " + common::yamlQuoted(hw.git_revision) + "\n";
  writeSection(text, "limits", kHardwareLimitFields, hw.limits);
  writeSection(text, "params", controller::kFsmParamFields, hw.params);
  text += std::string(kChecksumKey) + common::yamlQuoted(hardwareChecksum(text)) + "\n";
  return text;
}

HardwareParams hardwareParamsFromText(std::string_view text, const std::string& source) {
  return common::rethrowAs<HardwareFileError>([&] {
    const YAML::Node root = common::parseYamlMap(std::string(text), source);
    return fromRoot(common::YamlMap(root, source), text, source);
  });
}

HardwareParams readHardwareParams(const std::string& path) {
  return hardwareParamsFromText(
      common::rethrowAs<HardwareFileError>([&] { return common::readInputFile(path); }), path);
}

}  // namespace hoptune::robot
