#pragma once
/// @file
/// The GIF version of the gait viewer: the same frames (sim/animation_frames.h)
/// drawn by gnuplot's `gif animate` terminal through common::runGnuplotScript,
/// in the world frame with the camera following the hip as in the page.

#include <string>
#include <vector>

#include "sim/animation_frames.h"
#include "sim/animation_page.h"

namespace hoptune::sim {

/// The most frames a GIF gets; longer runs are thinned (thinFrames()).
constexpr int kGifMaxFrames = 150;

/// Writes `gif_path` from `frames`, thinned to at most `max_frames`, each
/// frame shown for the simulated time it stands for (so the GIF plays in
/// real time), but never less than 0.02 s (browsers show shorter GIF delays
/// as 0.1 s). Returns false with the reason in `error` when there are no
/// frames or gnuplot is missing or fails.
bool writeAnimationGif(const std::string& gif_path, const std::vector<AnimationFrame>& frames,
                       const AnimationInfo& info, std::string* error,
                       int max_frames = kGifMaxFrames);

}  // namespace hoptune::sim
