#include "robot/hardware_params.h"

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <fstream>
#include <sstream>

#include "common/checksum.h"
#include "common/exact_number.h"
#include "common/text.h"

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
  if (value.empty()) refuse(source, "field '" + key + "' is empty");
  for (const char c : value) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      refuse(source, "field '" + key + "' contains a control character");
    }
  }
}

// One {value, unit} entry of the limits or params section.
double readEntry(const YAML::Node& entry, const std::string& section, const char* key,
                 const char* unit, const std::string& source) {
  const std::string name = section + "." + key;
  if (!entry.IsMap()) {
    refuse(source, "field '" + name + "': expected {value: <number>, unit: \"" + unit +
                       "\"}, found " + describe(entry));
  }
  bool have_value = false, have_unit = false;
  double value = 0.0;
  for (const auto& item : entry) {
    const std::string item_key = item.first.IsScalar() ? item.first.Scalar() : describe(item.first);
    const YAML::Node& item_value = item.second;
    if (item_key == "value" && !have_value) {
      have_value = true;
      // A quoted scalar is a string in YAML, hence the tag test.
      const bool plain = item_value.IsScalar() && item_value.Tag() != "!";
      if (!plain || !common::parseExact(item_value.Scalar(), value)) {
        refuse(source,
               "field '" + name + "': value " + describe(item_value) + " is not a plain number");
      }
    } else if (item_key == "unit" && !have_unit) {
      have_unit = true;
      if (!item_value.IsScalar() || item_value.Scalar() != unit) {
        refuse(source, "field '" + name + "': unit " + describe(item_value) + ", expected '" +
                           unit + "' (a file from another schema?)");
      }
    } else {
      refuse(source, "field '" + name + "': unexpected or repeated key '" + item_key +
                         "'; expected exactly value and unit");
    }
  }
  if (!have_value) refuse(source, "field '" + name + "': missing value");
  if (!have_unit) refuse(source, "field '" + name + "': missing unit '" + std::string(unit) + "'");
  return value;
}

// Reads a section whose fields are given by `fields` (key, unit, member).
template <typename Struct, typename Fields>
void readSection(const YAML::Node& node, const std::string& section, const Fields& fields,
                 Struct& out, const std::string& source) {
  if (!node.IsMap()) {
    refuse(source, "field '" + section + "': expected a map, found " + describe(node));
  }
  bool seen[std::tuple_size<Fields>::value] = {};
  for (const auto& item : node) {
    const std::string key = item.first.IsScalar() ? item.first.Scalar() : describe(item.first);
    std::size_t index = fields.size();
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (key == fields[i].key) index = i;
    }
    if (index == fields.size()) {
      refuse(source, "unknown field '" + section + "." + key + "'");
    }
    if (seen[index]) refuse(source, "field '" + section + "." + key + "' appears twice");
    seen[index] = true;
    out.*(fields[index].member) =
        readEntry(item.second, section, fields[index].key, fields[index].unit, source);
  }
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (!seen[i]) {
      refuse(source,
             "missing field '" + section + "." + fields[i].key + "' [" + fields[i].unit + "]");
    }
  }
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

std::string readString(const YAML::Node& node, const std::string& key, const std::string& source) {
  if (!node.IsScalar()) {
    refuse(source, "field '" + key + "': expected a string, found " + describe(node));
  }
  checkMetadata(key, node.Scalar(), source);
  return node.Scalar();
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

HardwareParams fromRoot(const YAML::Node& root, std::string_view text, const std::string& source) {
  if (!root.IsMap()) refuse(source, "expected a map at the top level, found " + describe(root));

  // The schema version decides how the rest (checksum included) is read.
  const YAML::Node version_node = root["schema_version"];
  if (!version_node) {
    refuse(source, "missing field 'schema_version' (expected " +
                       std::to_string(kHardwareSchemaVersion) + ")");
  }
  double version = 0.0;
  if (!version_node.IsScalar() || !common::parseExact(version_node.Scalar(), version)) {
    refuse(source, "field 'schema_version': value " + describe(version_node) +
                       " is not a number (expected " + std::to_string(kHardwareSchemaVersion) +
                       ")");
  }
  if (version != kHardwareSchemaVersion) {
    refuse(source, "field 'schema_version': value " + version_node.Scalar() + ", but this " +
                       "controller reads schema " + std::to_string(kHardwareSchemaVersion) +
                       (version < kHardwareSchemaVersion
                            ? " (stale file: export the parameters again with hoptune export)"
                            : " (file from a newer hoptune: update the controller)"));
  }

  // Checksum over every byte before the last line.
  std::string_view body, stated;
  if (!splitChecksum(text, body, stated)) {
    refuse(source, "missing field 'checksum': the last line must be checksum: \"fnv1a64:...\"");
  }
  const std::string expected = hardwareChecksum(body);
  if (stated != expected) {
    refuse(source, "field 'checksum': value '" + std::string(stated) +
                       "' does not match the content, which hashes to '" + expected +
                       "' (the file was edited or corrupted; export it again)");
  }

  for (const auto& item : root) {
    const std::string key = item.first.IsScalar() ? item.first.Scalar() : describe(item.first);
    bool known = false;
    for (const char* valid : kTopLevelKeys) known = known || key == valid;
    if (!known) refuse(source, "unknown field '" + key + "'");
  }
  for (const char* key : kTopLevelKeys) {
    if (!root[key]) refuse(source, std::string("missing field '") + key + "'");
  }
  // yaml-cpp keeps both entries of a repeated key; count them.
  for (const char* key : kTopLevelKeys) {
    int count = 0;
    for (const auto& item : root) count += item.first.IsScalar() && item.first.Scalar() == key;
    if (count > 1) refuse(source, std::string("field '") + key + "' appears twice");
  }

  HardwareParams hw;
  hw.schema_version = kHardwareSchemaVersion;
  hw.robot_model = readString(root["robot_model"], "robot_model", source);
  if (hw.robot_model != kRobotModel) {
    refuse(source, "field 'robot_model': value '" + hw.robot_model +
                       "', but this controller is for '" + kRobotModel + "'");
  }
  hw.model_file = readString(root["model_file"], "model_file", source);
  hw.model_hash = readString(root["model_hash"], "model_hash", source);
  hw.source_study = readString(root["source_study"], "source_study", source);
  hw.git_revision = readString(root["git_revision"], "git_revision", source);
  readSection(root["limits"], "limits", kHardwareLimitFields, hw.limits, source);
  readSection(root["params"], "params", controller::kFsmParamFields, hw.params, source);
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
    refuse(source, "field 'schema_version': value " + std::to_string(hw.schema_version) +
                       ", this code writes " + std::to_string(kHardwareSchemaVersion));
  }
  checkMetadata("robot_model", hw.robot_model, source);
  if (hw.robot_model != kRobotModel) {
    refuse(source,
           "field 'robot_model': value '" + hw.robot_model + "', expected '" + kRobotModel + "'");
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
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    refuse(source, std::string("not valid YAML: ") + e.what());
  }
  try {
    return fromRoot(root, text, source);
  } catch (const YAML::Exception& e) {
    refuse(source, std::string("unexpected YAML structure: ") + e.what());
  }
}

HardwareParams readHardwareParams(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) refuse(path, "cannot open the hardware parameter file");
  std::ostringstream text;
  text << file.rdbuf();
  if (!file && !file.eof()) refuse(path, "read failed");
  return hardwareParamsFromText(text.str(), path);
}

}  // namespace hoptune::robot
