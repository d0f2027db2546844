#include "hoptune/cli_range.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "common/exact_number.h"
#include "controller/fsm_params.h"

namespace hoptune::app {
namespace {

std::string rangeDescription(const std::string& lo, const std::string& hi,
                             const std::string& unit) {
  return "[" + lo + ", " + hi + "]" + (unit.empty() ? "" : " " + unit);
}

/// Levenshtein distance between `a` and `b`.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// " did you mean 'x'?" for the closest of `names` within 3 edits, or "".
std::string closest(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = 4;
  for (const std::string& name : names) {
    const std::size_t d = editDistance(word, name);
    if (d < best_distance) best_distance = d, best = name;
  }
  return best.empty() ? "" : "; did you mean '" + best + "'?";
}

}  // namespace

std::string usageHint(CLI::App& app, const std::vector<std::string>& args) {
  if (args.empty() || args[0].rfind("-", 0) == 0) return {};
  std::vector<std::string> commands;
  CLI::App* sub = nullptr;
  for (CLI::App* candidate : app.get_subcommands({})) {
    commands.push_back(candidate->get_name());
    if (candidate->get_name() == args[0]) sub = candidate;
  }
  if (sub == nullptr) return "hoptune: unknown command '" + args[0] + "'" + closest(args[0], commands) + "\n";
  std::vector<std::string> options;
  for (const CLI::Option* option : sub->get_options())
    for (const std::string& name : option->get_lnames()) options.push_back("--" + name);
  std::string hint;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--") break;
    if (args[i].rfind("--", 0) != 0) continue;
    const std::string word = args[i].substr(0, args[i].find('='));
    if (std::find(options.begin(), options.end(), word) == options.end())
      hint += "hoptune " + args[0] + ": unknown option '" + word + "'" + closest(word, options) + "\n";
  }
  return hint;
}

CLI::Validator realIn(double lo, double hi, const std::string& unit) {
  const std::string range =
      rangeDescription(common::formatExactG(lo), common::formatExactG(hi), unit);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        double value = 0.0;
        if (!common::parseExact(text, value) || !std::isfinite(value))
          return text + " is not a number in " + range;
        if (value < lo || value > hi) return text + " is outside " + range;
        return {};
      },
      range, "REAL_IN");
}

CLI::Validator wholeIn(long long lo, long long hi, const std::string& unit) {
  const std::string range = rangeDescription(std::to_string(lo), std::to_string(hi), unit);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long long value = std::strtoll(text.c_str(), &end, 10);
        if (text.empty() || *end != '\0' || errno == ERANGE)
          return text + " is not a whole number in " + range;
        if (value < lo || value > hi) return text + " is outside " + range;
        return {};
      },
      range, "WHOLE_IN");
}

CLI::Validator desiredSpeed() {
  const auto* field = controller::findFsmParamField("xdot_d");
  return realIn(field->min, field->max, field->unit);
}

}  // namespace hoptune::app
