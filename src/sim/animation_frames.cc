#include "sim/animation_frames.h"

#include <cmath>
#include <stdexcept>

namespace hoptune::sim {
namespace {

AnimationFrame frameOf(const KenkenModel& model, SimTK::State& scratch, const Sample& s) {
  model.setConfiguration(scratch, s.q);
  model.multibodySystem().realize(scratch, SimTK::Stage::Position);
  AnimationFrame f;
  f.t = s.t;
  f.points = model.linkPoints(scratch);
  f.contact = s.foot_switch;
  f.grf_x = s.grf_x;
  f.grf_z = s.grf_z;
  f.phase = s.phase;
  f.xd = s.u.xd;
  f.phi = s.q.phi;
  f.i1 = s.hip_current;
  f.i2 = s.knee_current;
  return f;
}

}  // namespace

std::vector<AnimationFrame> animationFrames(const KenkenModel& model,
                                            const std::vector<Sample>& samples, double max_rate) {
  if (!(max_rate > 0)) throw std::invalid_argument("animation frame rate must be positive");
  std::vector<AnimationFrame> frames;
  if (samples.empty()) return frames;
  SimTK::State scratch = model.defaultState();  // one state, reconfigured per frame
  constexpr double kTimeTolerance = 1e-9;       // [s] sample times are sums of intervals
  const double t0 = samples.front().t;
  long next = 0;  // index k of the next frame time t0 + k / max_rate
  for (size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    const bool last = i + 1 == samples.size();
    if (s.t + kTimeTolerance >= t0 + next / max_rate) {
      frames.push_back(frameOf(model, scratch, s));
      next = static_cast<long>(std::floor((s.t - t0 + kTimeTolerance) * max_rate)) + 1;
    } else if (last) {
      frames.push_back(frameOf(model, scratch, s));
    }
  }
  return frames;
}

std::vector<AnimationFrame> thinFrames(const std::vector<AnimationFrame>& frames, int max_frames) {
  if (max_frames < 2 || static_cast<long>(frames.size()) <= max_frames) return frames;
  // ceil((n − 1) / (max − 1)): the kept frames 0, stride, 2·stride, … and the last fit.
  const long n = static_cast<long>(frames.size());
  const long stride = (n - 1 + max_frames - 2) / (max_frames - 1);
  std::vector<AnimationFrame> out;
  for (long i = 0; i < n - 1; i += stride) out.push_back(frames[i]);
  out.push_back(frames.back());
  return out;
}

}  // namespace hoptune::sim
