#pragma once
/// @file
/// Exact decimal text of a double: the shortest decimal string that reads
/// back to the same double (std::to_chars without a precision; plain
/// notation for magnitudes in [1e-4, 1e15), otherwise scientific with a
/// decimal point, "1.0e-05", which YAML 1.1 readers also take as a float),
/// and its locale-independent parse (std::from_chars). Files written with these
/// round-trip bit for bit, which is what lets a hardware parameter file or a
/// recorded sensor stream reproduce a simulation exactly.
///
/// Non-finite values are written as "nan", "inf" and "-inf" and read back.

#include <cstddef>
#include <string>
#include <string_view>

namespace hoptune::common {

/// Longest text formatExact() can produce, without the terminating NUL.
inline constexpr std::size_t kExactNumberMaxLength = 32;

/// Shortest round-trip decimal text of `value` (e.g. "0.0005", "1.0e-05").
std::string formatExact(double value);

/// Same, into `buffer` (NUL-terminated, at least kExactNumberMaxLength + 1
/// bytes); returns the length. Never allocates, so the control loop's log
/// can use it.
std::size_t formatExact(double value, char* buffer, std::size_t capacity);

/// Shortest round-trip text in plain digits for magnitudes in [1e-3, 1e9)
/// ("14000000", "0.0025"), otherwise std::to_chars' shortest form ("1e-05",
/// "2.5e+09"). Model files are written with it.
std::string formatExactPlain(double value);

/// Whole numbers of magnitude below 1e15 in plain digits ("128"); any other
/// value through printf's %g at the fewest significant digits that read back
/// to the same double ("0.05", "1e-09"). Study files are written with it.
std::string formatExactG(double value);

/// Parses the whole of `text` as one decimal number (a leading '+' is
/// allowed, as in YAML). Returns false for anything else, including empty
/// text, trailing characters and hexadecimal.
bool parseExact(std::string_view text, double& value);

}  // namespace hoptune::common
