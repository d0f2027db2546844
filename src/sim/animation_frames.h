#pragma once
/// @file
/// The frames of a gait animation: at each kept output sample, the drawing
/// points of the robot in the world frame W (from the model's own frames and
/// stations, so a viewer does no kinematics), the toe contact and its ground
/// reaction force, the controller phase and the series the viewer plots.
///
/// Decimation: the time after the first sample is cut into slots of
/// 1 / max_rate, and each slot keeps its first sample (with a 1e-9 s
/// tolerance for the rounding of sample times), so a run of duration D has
/// at most D · max_rate + 1 frames, plus its last sample, which is always
/// kept so that the animation ends where the run did. With the model's 1 ms
/// output interval and the default 100 frames/s that is every tenth sample.

#include <vector>

#include "sim/kenken_model.h"

namespace hoptune::sim {

struct AnimationFrame {
  double t = 0;            ///< [s]
  LinkPoints points;       ///< In W [m].
  bool contact = false;    ///< Foot switch closed.
  double grf_x = 0, grf_z = 0;  ///< Ground reaction force on the toe [N].
  int phase = -1;          ///< Controller phase (controller::Phase), −1 for open loop.
  double xd = 0;           ///< Forward speed of the hip [m/s].
  double phi = 0;          ///< Body pitch [rad].
  double i1 = 0, i2 = 0;   ///< Held servovalve currents [A].
};

/// The default frame rate of an animation [frames per second of simulated time].
constexpr double kAnimationFrameRate = 100.0;

/// The frames of `samples` (in time order), at most `max_rate` per second of
/// simulated time (see the file comment). Throws std::invalid_argument for
/// a `max_rate` that is not positive.
std::vector<AnimationFrame> animationFrames(const KenkenModel& model,
                                            const std::vector<Sample>& samples,
                                            double max_rate = kAnimationFrameRate);

/// Frames 0, stride, 2·stride, … and the last, at most `max_frames` (≥ 2) in
/// all (for a GIF): stride = ceil((n − 1) / (max_frames − 1)) for n frames.
std::vector<AnimationFrame> thinFrames(const std::vector<AnimationFrame>& frames, int max_frames);

}  // namespace hoptune::sim
