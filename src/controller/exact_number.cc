#include "controller/exact_number.h"

#include <charconv>
#include <system_error>

namespace hoptune::controller {

std::size_t formatExact(double value, char* buffer, std::size_t capacity) {
  if (capacity == 0) return 0;
  // Shortest round-trip form: to_chars without a format or precision.
  const auto result = std::to_chars(buffer, buffer + capacity - 1, value);
  const std::size_t length =
      result.ec == std::errc() ? static_cast<std::size_t>(result.ptr - buffer) : 0;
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

}  // namespace hoptune::controller
