#include "controller/fsm_params.h"

#include <cstddef>
#include <fstream>
#include <string_view>

#include "common/exact_number.h"
#include "common/yaml_reader.h"
#include "controller/four_bar.h"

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

[[noreturn]] void throwOutOfRange(const std::string& source,
                                  const FsmParamField& field, double value,
                                  const std::string& range,
                                  const char* why = nullptr) {
  std::string message = source + ": key '" + field.key + "' = " +
                        common::formatExact(value) +
                        " is outside the valid range " + range;
  if (why != nullptr) message += std::string(" (") + why + ")";
  throw ParamError(message);
}

// Every key is required: the unknown ones are refused first (a misspelt key
// is reported as itself, not as the key it was meant to be), then each
// field is read in its record's range.
FsmParams fromMap(common::YamlMap root, const std::string& source) {
  for (const FsmParamField& field : kFsmParamFields) root.has(field.key);
  root.finish();
  FsmParams params;
  for (const FsmParamField& field : kFsmParamFields) {
    params.*(field.member) = root.field(field, common::formatExact);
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
  return common::rethrowAs<ParamError>([&] {
    return fromMap(common::YamlMap(common::parseYamlMap(yaml_text, source), source), source);
  });
}

FsmParams readFsmParams(const std::string& path) {
  return fsmParamsFromYaml(
      common::rethrowAs<ParamError>([&] { return common::readInputFile(path); }), path);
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
