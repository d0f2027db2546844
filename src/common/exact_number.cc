#include "common/exact_number.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <system_error>

namespace hoptune::common {

std::size_t formatExact(double value, char* buffer, std::size_t capacity) {
  if (capacity == 0) return 0;
  // Shortest round-trip digits (to_chars without a precision): plain
  // notation for ordinary magnitudes (0.0005), scientific otherwise.
  const double magnitude = std::abs(value);
  const bool plain = value == 0.0 || (magnitude >= 1e-4 && magnitude < 1e15);
  char* const end = buffer + capacity - 1;
  const auto result = std::to_chars(
      buffer, end, value, plain ? std::chars_format::fixed : std::chars_format::scientific);
  std::size_t length = result.ec == std::errc() ? static_cast<std::size_t>(result.ptr - buffer) : 0;
  // YAML 1.1 readers take "1e-05" for a string; "1.0e-05" is a float.
  const std::string_view text(buffer, length);
  const std::size_t e = text.find('e');
  if (e != std::string_view::npos && text.find('.') == std::string_view::npos) {
    if (length + 2 > capacity - 1) {
      length = 0;
    } else {
      std::memmove(buffer + e + 2, buffer + e, length - e);
      buffer[e] = '.';
      buffer[e + 1] = '0';
      length += 2;
    }
  }
  buffer[length] = '\0';
  return length;
}

std::string formatExact(double value) {
  char buffer[kExactNumberMaxLength + 1];
  const std::size_t length = formatExact(value, buffer, sizeof(buffer));
  return std::string(buffer, length);
}

bool parseExact(std::string_view text, double& value) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') {
    ++first;
    if (first != last && *first == '-') return false;  // "+-1" is not a number
  }
  if (first == last) return false;
  const auto result = std::from_chars(first, last, value, std::chars_format::general);
  return result.ec == std::errc() && result.ptr == last;
}

std::string formatExactPlain(double value) {
  char buffer[400];  // fixed notation of a value just below 1e9 with 17 digits
  const double magnitude = std::abs(value);
  const auto result = magnitude >= 1e-3 && magnitude < 1e9
                          ? std::to_chars(buffer, buffer + sizeof buffer, value,
                                          std::chars_format::fixed)
                          : std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string formatExactG(double value) {
  char buffer[64];
  if (value == std::floor(value) && std::abs(value) < 1e15) {
    std::snprintf(buffer, sizeof buffer, "%.0f", value);
    return buffer;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
    if (std::strtod(buffer, nullptr) == value) return buffer;
  }
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

}  // namespace hoptune::common
