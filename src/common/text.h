#pragma once
/// @file
/// Text for reports and data files: numbers in Markdown tables, YAML
/// double-quoted scalars and gnuplot string literals. One copy of each, so
/// that every report prints a missing value and every file quotes a string
/// the same way.

#include <string>

namespace hoptune::common {

/// `value` through printf's `format` (one double conversion, for example
/// "%.4g" or "%.2f"), or "–" (an en dash) when it is NaN or infinite: a
/// table cell for a value that does not exist, such as the radius of a gait
/// that fell.
std::string tableNumber(double value, const char* format = "%.4g");

/// A YAML double-quoted scalar: `"`, `\`, newline and tab escaped, so that
/// any string reads back as itself.
std::string yamlQuoted(const std::string& text);

/// A CSV field in double quotes (RFC 4180: a quote inside is doubled), with
/// newlines turned into spaces so that a record stays on one line.
std::string csvQuoted(const std::string& text);

/// A gnuplot single-quoted string literal ('' stands for a quote inside), so
/// that a title or a path is data to gnuplot, never a command.
std::string gnuplotQuoted(const std::string& text);

}  // namespace hoptune::common
