#pragma once
/// @file
/// A double as a JSON value: the number, or null when it is NaN or infinite
/// (JSON has no such numbers; nlohmann::json would write null anyway, but
/// implicitly), and back: numberOrNaN reads such a value. Header-only; it needs nlohmann_json, not hoptune_common's
/// library.

#include <cmath>

#include <nlohmann/json.hpp>

namespace hoptune::common {

/// `value`, or null when it is not finite.
inline nlohmann::json jsonNumber(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

/// The number `j` holds, or NaN when it is null (or not a number): the
/// inverse of jsonNumber for the records hoptune writes.
inline double numberOrNaN(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : std::nan("");
}

}  // namespace hoptune::common
