#pragma once
/// @file
/// A double as a JSON value: the number, or null when it is NaN or infinite
/// (JSON has no such numbers; nlohmann::json would write null anyway, but
/// implicitly). Header-only; it needs nlohmann_json, not hoptune_common's
/// library.

#include <cmath>

#include <nlohmann/json.hpp>

namespace hoptune::common {

/// `value`, or null when it is not finite.
inline nlohmann::json jsonNumber(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace hoptune::common
