#include "common/field.h"

#include <cmath>

namespace hoptune::common {
namespace {

bool minOpen(Ends ends) { return ends == Ends::kOpenMin || ends == Ends::kOpen; }
bool maxOpen(Ends ends) { return ends == Ends::kOpenMax || ends == Ends::kOpen; }
bool isEmpty(const char* text) { return text == nullptr || *text == '\0'; }

// A Markdown table cell: '|' would end the cell, a newline the row.
std::string cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') {
      out += "\\|";
    } else {
      out += c == '\n' ? ' ' : c;
    }
  }
  return out;
}

}  // namespace

std::string intervalText(double min, double max, Ends ends, NumberFormat format) {
  return (minOpen(ends) ? "(" : "[") + format(min) + ", " + format(max) +
         (maxOpen(ends) ? ")" : "]");
}

bool inInterval(double value, double min, double max, Ends ends) {
  // Written so that NaN fails.
  const bool above_min = minOpen(ends) ? value > min : value >= min;
  const bool below_max = maxOpen(ends) ? value < max : value <= max;
  return above_min && below_max;
}

std::array<double, 2> nearestOutside(double min, double max, Ends ends) {
  return {minOpen(ends) ? min : std::nextafter(min, -kInfinity),
          maxOpen(ends) ? max : std::nextafter(max, kInfinity)};
}

std::string markdownReference(const std::vector<ReferenceRow>& rows) {
  std::string text =
      "| key | unit | valid range | default | meaning |\n"
      "| --- | --- | --- | --- | --- |\n";
  for (const ReferenceRow& row : rows) {
    text += "| `" + cell(row.key) + "` | " + cell(row.unit) + " | " + cell(row.range) + " | " +
            cell(row.default_value) + " | " + cell(row.doc) + " |\n";
  }
  return text;
}

namespace internal {

void appendRecordProblems(std::vector<std::string>& problems, const char* key, const char* unit,
                          double min, double max, Ends ends, const char* doc, double default_value,
                          NumberFormat format) {
  const std::string name = isEmpty(key) ? "<no key>" : key;
  if (isEmpty(key)) problems.push_back(name + ": empty key");
  if (isEmpty(unit)) problems.push_back(name + ": empty unit");
  if (isEmpty(doc)) problems.push_back(name + ": empty doc");
  const std::string range = intervalText(min, max, ends, format);
  if (std::isnan(min) || std::isnan(max) || min > max || (min == max && ends != Ends::kClosed)) {
    problems.push_back(name + ": empty range " + range);
  }
  if (!inInterval(default_value, min, max, ends)) {
    problems.push_back(name + ": default " + format(default_value) + " outside " + range);
  }
}

std::string defaultText(double value, NumberFormat format) {
  return std::isnan(value) ? "–" : format(value);
}

}  // namespace internal
}  // namespace hoptune::common
