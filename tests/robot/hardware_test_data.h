#pragma once
/// @file
/// Test data shared by the robot-side tests: Kenken's hardware limits as
/// `hoptune export` fills them from studies/models/kenken.yaml (the model is
/// their source; these are copies for tests that must not depend on
/// src/sim), the committed baseline parameters, and a smooth hopping-like
/// sensor stream.

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "robot/frame_protocol.h"
#include "controller/fsm_params.h"
#include "robot/hardware_params.h"

namespace hoptune::robot::test {

inline std::string sourceDir() {
  const char* dir = std::getenv("HOPTUNE_SOURCE_DIR");
  return dir != nullptr ? dir : ".";
}

/// studies/models/kenken.yaml: rated current, joint stops; leg lengths of
/// the knee stops with l = 0.18 m (0.18 √(5 + 4 cos q2)).
inline HardwareLimits kenkenLimits() {
  HardwareLimits l;
  l.current_max = 0.010;
  l.hip_min = -1.2217;
  l.hip_max = 0.5236;
  l.knee_min = -2.1049;
  l.knee_max = -0.5794;
  l.ankle_min = -2.618;
  l.ankle_max = -0.0873;
  l.leg_length_min = 0.18 * std::sqrt(5.0 + 4.0 * std::cos(l.knee_min));
  l.leg_length_max = 0.18 * std::sqrt(5.0 + 4.0 * std::cos(l.knee_max));
  return l;
}

inline controller::FsmParams baselineParams() {
  return controller::readFsmParams(sourceDir() + "/studies/fsm_baseline.yaml");
}

inline HardwareParams baselineHardware() {
  HardwareParams hw;
  hw.model_file = "studies/models/kenken.yaml";
  hw.model_hash = "0123456789abcdef";
  hw.source_study = "tests";
  hw.git_revision = "test-revision";
  hw.limits = kenkenLimits();
  hw.params = baselineParams();
  return hw;
}

/// The set of issue #18, finding 4: the baseline with its fall checks,
/// its pitch gain and its sensor sanity opened up, and its own limits
/// section loosened to match, so that it passes every check of the file
/// alone (readHardwareParams) but not the robot's limits.
inline HardwareParams loosenedHardware() {
  HardwareParams hw = baselineHardware();
  hw.params.fall_z_min = 1e-300;
  hw.params.fall_phi_max = 1.5;
  hw.params.k_p = 1.0;
  hw.limits.fall_z_min_floor = 1e-300;
  hw.limits.fall_phi_max_ceiling = 1.5;
  hw.limits.position_gain_max = 1.0;
  hw.limits.x_abs_max = 1e300;
  hw.limits.z_min = -1e300;
  hw.limits.z_max = 1e300;
  hw.limits.linear_rate_max = 1e300;
  return hw;
}

/// The robot limits file committed for Kenken.
inline std::string robotLimitsFile() { return sourceDir() + "/config/kenken_robot_limits.yaml"; }

/// A smooth stream of `count` frames every `period` seconds from t = 0: hops
/// at 2 Hz, the foot switch closed from 0.3 s to 0.45 s of each 0.5 s. All
/// values lie well inside the sanity limits and rates of kenkenLimits().
inline std::vector<SensorFrame> hoppingStream(int count, double period = 0.0005) {
  constexpr double kTwoPi = 6.283185307179586;
  std::vector<SensorFrame> frames;
  for (int k = 0; k < count; ++k) {
    const double t = k * period;
    SensorFrame f;
    f.seq = static_cast<std::uint64_t>(k) + 1;
    f.reading.t = t;
    f.reading.x = t;
    f.reading.z = 0.5 + 0.08 * std::sin(kTwoPi * 2.0 * t);
    f.reading.phi = 0.1 * std::sin(kTwoPi * 2.0 * t);
    f.reading.q1 = -0.4 + 0.3 * std::sin(kTwoPi * 2.0 * t);
    f.reading.q2 = -1.0 + 0.3 * std::sin(kTwoPi * 2.0 * t + 1.0);
    f.reading.q3 = f.reading.q2 + 0.05 * std::sin(kTwoPi * 4.0 * t);
    const double phase = std::fmod(t, 0.5);
    f.reading.foot_switch = phase >= 0.3 && phase < 0.45;
    frames.push_back(f);
  }
  return frames;
}

/// `text` with its checksum line replaced by one that matches the rest, as
/// a careless editor with the tool at hand could produce.
inline std::string reseal(const std::string& text) {
  std::string body = text;
  const std::size_t at = body.rfind("\nchecksum: ");
  if (at != std::string::npos) body.resize(at + 1);
  if (!body.empty() && body.back() != '\n') body += '\n';
  return body + "checksum: \"" + hardwareChecksum(body) + "\"\n";
}

}  // namespace hoptune::robot::test
