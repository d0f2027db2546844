#pragma once
/// @file
/// The gait viewer: one self-contained HTML page (no network, no external
/// script, style or font) that plays the frames of a run (sim/animation_frames.h)
/// in the world frame beside plots of forward speed, pitch and valve
/// currents. The frames are embedded as JSON (format "hoptune-animation-1",
/// positions rounded to 0.1 mm); the page's script only scales and draws
/// them. docs/viewer.md describes the page, its URL hash (#t=0.5&paused)
/// and the drawn-state element #frame-state that tests read.

#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/animation_frames.h"

namespace hoptune::sim {

/// What the page says about the run besides its frames.
struct AnimationInfo {
  std::string title;
  /// The controller's desired forward speed [m/s], drawn beside the speed;
  /// NaN when there is none (open loop).
  double desired_speed = std::numeric_limits<double>::quiet_NaN();
};

/// The embedded data: columns t, p (per frame the eight drawing points as
/// x, z pairs in the order of `points`), contact, grf, phase, xd, phi, i1,
/// i2, and the phase names of src/controller. Positions are rounded to
/// 0.1 mm, forces to 0.1 N, currents to 1 µA; non-finite values are null.
nlohmann::json animationJson(const std::vector<AnimationFrame>& frames, const AnimationInfo& info);

/// The page, with animationJson() embedded.
std::string animationHtml(const std::vector<AnimationFrame>& frames, const AnimationInfo& info);

}  // namespace hoptune::sim
