#include "controller/fsm_params.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <sstream>
#include <string_view>
#include <system_error>

#include "controller/four_bar.h"
#include "common/exact_number.h"

namespace hoptune::controller {

// Every field is a double with a descriptor; adding a field without one
// breaks this.
static_assert(sizeof(FsmParams) == kFsmParamFields.size() * sizeof(double),
              "each FsmParams field needs an entry in kFsmParamFields");

namespace {

// The values of a switch, as its messages and the reference write them.
constexpr const char* kSwitchValues = "{0, 1}";

// "[0, 1] A/rad": the range of `field` as its messages and file comments
// state it.
std::string formatRange(const FsmParamField& field) {
  return common::rangeText(field, common::formatExact);
}

// The text of a range that another field narrows `field` to, in its unit.
std::string formatRange(const FsmParamField& field, double min, double max,
                        common::Ends ends) {
  return common::intervalText(min, max, ends, common::formatExact) + " " +
         field.unit;
}

std::string validKeyList() {
  std::string list;
  for (const FsmParamField& field : kFsmParamFields) {
    if (!list.empty()) list += ", ";
    list += field.key;
  }
  return list;
}

// "source:line" when the position of the offending node is known.
std::string where(const std::string& source, const YAML::Mark& mark) {
  if (mark.is_null()) return source;
  return source + ":" + std::to_string(mark.line + 1);
}

[[noreturn]] void throwOutOfRange(const std::string& source,
                                  const FsmParamField& field, double value,
                                  const std::string& range,
                                  const char* why = nullptr) {
  std::string message = source + ": key '" + field.key + "': value " +
                        common::formatExact(value) +
                        " is outside the valid range " + range;
  if (why != nullptr) message += std::string(" (") + why + ")";
  throw ParamError(message);
}

// Locale-independent parse of a plain YAML number; false unless the whole
// text is one finite or non-finite decimal number.
bool parseNumber(const std::string& text, double& value) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;  // YAML allows "+1.5"
  if (first == last) return false;
  const auto result = std::from_chars(first, last, value);
  return result.ec == std::errc() && result.ptr == last;
}

std::string describeNode(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Undefined:
      break;
  }
  return "undefined";
}

FsmParams fromNode(const YAML::Node& root, const std::string& source) {
  if (!root.IsMap()) {
    throw ParamError(source +
                     ": expected a map of FsmParams keys at the top level, "
                     "found " +
                     describeNode(root));
  }
  FsmParams params;
  bool seen[kFsmParamFields.size()] = {};
  for (const auto& entry : root) {
    const YAML::Node& key_node = entry.first;
    const YAML::Node& value_node = entry.second;
    const std::string key =
        key_node.IsScalar() ? key_node.Scalar() : describeNode(key_node);
    const FsmParamField* field = findFsmParamField(key);
    if (field == nullptr) {
      throw ParamError(where(source, key_node.Mark()) + ": unknown key '" +
                       key + "' (value " + describeNode(value_node) +
                       "); valid keys are: " + validKeyList());
    }
    const std::size_t index =
        static_cast<std::size_t>(field - kFsmParamFields.data());
    if (seen[index]) {
      throw ParamError(where(source, key_node.Mark()) + ": key '" + key +
                       "' appears twice (value " + describeNode(value_node) +
                       "); valid range " + formatRange(*field));
    }
    seen[index] = true;
    double value = 0.0;
    // A quoted scalar ("0.5") is a string in YAML, hence the tag test.
    const bool plain_scalar =
        value_node.IsScalar() && value_node.Tag() != "!";
    if (!plain_scalar || !parseNumber(value_node.Scalar(), value)) {
      throw ParamError(where(source, value_node.Mark()) + ": key '" + key +
                       "': value " + describeNode(value_node) +
                       " is not a plain number; expected a number in the "
                       "valid range " +
                       formatRange(*field));
    }
    params.*(field->member) = value;
  }
  for (std::size_t i = 0; i < kFsmParamFields.size(); ++i) {
    if (!seen[i]) {
      throw ParamError(source + ": missing key '" + kFsmParamFields[i].key +
                       "' (no value given); expected a number in the valid "
                       "range " +
                       formatRange(kFsmParamFields[i]));
    }
  }
  validate(params, source);
  return params;
}

}  // namespace

bool isSwitch(const FsmParamField& field) {
  return std::string_view(field.unit) == "-";
}

void validate(const FsmParams& params, const std::string& source) {
  if (const FsmParamField* field =
          common::firstOutOfRange(kFsmParamFields, params)) {
    throwOutOfRange(source, *field, params.*(field->member),
                    formatRange(*field));
  }
  // Leg lengths must be reachable by the ideal four-bar, r ∈ [l, 3 l].
  const double reach_min = minReach(params.link_length);
  const double reach_max = maxReach(params.link_length);
  for (const char* key : {"r_max", "r_0", "r_ret"}) {
    const FsmParamField& field = *findFsmParamField(key);
    const double value = params.*(field.member);
    const common::Ends ends = common::Ends::kClosed;
    if (!common::inInterval(value, reach_min, reach_max, ends)) {
      throwOutOfRange(source, field, value,
                      formatRange(field, reach_min, reach_max, ends),
                      "reach [l, 3 l] of the four-bar with link_length l");
    }
  }
  // The low-pass cut-off must lie below the Nyquist frequency.
  const double nyquist = 0.5 / params.sample_period;
  const FsmParamField& cutoff = *findFsmParamField("rate_cutoff_frequency");
  const common::Ends below = common::Ends::kOpenMax;
  if (!common::inInterval(params.rate_cutoff_frequency, cutoff.min, nyquist,
                          below)) {
    throwOutOfRange(source, cutoff, params.rate_cutoff_frequency,
                    formatRange(cutoff, cutoff.min, nyquist, below),
                    "below the Nyquist frequency 1/(2 sample_period)");
  }
  // Switches of the extensions: exactly 0 (the paper's law) or 1.
  for (const FsmParamField& field : kFsmParamFields) {
    if (!isSwitch(field)) continue;
    const double value = params.*(field.member);
    if (!(value == 0.0 || value == 1.0)) {
      throwOutOfRange(source, field, value, kSwitchValues,
                      "a switch: 0 = the paper's law, 1 = the extension");
    }
  }
}

FsmParams fsmParamsFromYaml(const std::string& yaml_text,
                            const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ParamError(source + ": not valid YAML: " + e.what());
  }
  return fromNode(root, source);
}

FsmParams readFsmParams(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw ParamError(path + ": cannot open the parameter file");
  std::ostringstream text;
  text << file.rdbuf();
  return fsmParamsFromYaml(text.str(), path);
}

std::string fsmParamsToYaml(const FsmParams& params) {
  std::string text =
      "# hoptune FsmParams (src/controller/fsm_params.h). SI units; the\n"
      "# comment after each value gives its unit and valid range.\n";
  for (const FsmParamField& field : kFsmParamFields) {
    text += field.key;
    text += ": ";
    text += common::formatExact(params.*(field.member));
    text += "  # ";
    text += formatRange(field);
    text += "\n";
  }
  return text;
}

void writeFsmParams(const FsmParams& params, const std::string& path) {
  std::ofstream file(path);
  if (!file) throw ParamError(path + ": cannot open for writing");
  file << fsmParamsToYaml(params);
  file.close();
  if (!file) throw ParamError(path + ": write failed");
}

const FsmParamField* findFsmParamField(std::string_view key) {
  return common::findField(kFsmParamFields, key);
}

std::vector<common::ReferenceRow> fsmParamsReference() {
  std::vector<common::ReferenceRow> rows;
  common::appendReferenceRows(rows, kFsmParamFields, FsmParams{}, "",
                              common::formatExact);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (isSwitch(kFsmParamFields[i])) rows[i].range = kSwitchValues;
  }
  return rows;
}

}  // namespace hoptune::controller
