#include "sim/actuator_rig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace hoptune::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The servo gain `hoptune actuator --mode servo` uses by default
// (apps/hoptune/actuator_command.cc; RigOptions has no default of its own).
constexpr double kAppDefaultGain = 0.5;  // [A/m]

TEST(ActuatorRigTest, ServoTracksTwoHertzSine) {
  // Paper Fig. 14: the piston-position servo i = K (x_ref − x) driving the
  // bench's 5 kg load along a 2 Hz, 20 mm sine.
  //
  // Physics: a flow-control valve makes the piston speed proportional to
  // the current, ẋ ≈ v± i / i_rated, where v+ = noLoadSpeed() extending and
  // v− = v+ √(A2/A1) retracting (the rod end then meters the supply; see
  // HydraulicActuatorTest.BenchNoLoadRetractionSpeedMatchesOrificeLaw). The
  // load and friction forces, under 70 N against a 2200 N stall force, cost
  // under 2 % of that speed. With i = K e the loop is first order with
  // bandwidth ω± = K v± / i_rated (110 and 91 rad/s), valid while the
  // current stays below its limit. The steady error for x_ref = A sin ωt has
  // amplitude e± = A ω / √(ω² + ω±²); half a period each way gives an RMS
  // error of √((e+² + e−²)/4) = 1.77 mm. The piecewise treatment, the valve
  // lag (250 Hz) and the 0.5 ms sample-and-hold (together ~1 ms of delay,
  // under 1° of phase at 2 Hz) and the friction leave a few percent; 15 %
  // either way is the bound.
  const HydraulicParams hp;
  RigOptions opt;
  opt.servo_gain = kAppDefaultGain;
  opt.ref_amplitude = 0.02;
  opt.ref_frequency = 2.0;
  opt.duration = 1.0;
  const RigResult r = runActuatorRig(hp, OpenLoopSchedule{}, opt);
  ASSERT_TRUE(r.error.empty()) << r.error;
  const double w = 2 * kPi * opt.ref_frequency;
  const double w_extend = opt.servo_gain * noLoadSpeed(hp, 1.0) / hp.rated_current;
  const double w_retract = w_extend * std::sqrt(hp.rodArea() / hp.capArea());
  const double e_extend = opt.ref_amplitude * w / std::hypot(w, w_extend);
  const double e_retract = opt.ref_amplitude * w / std::hypot(w, w_retract);
  const double rms_expected = std::sqrt((e_extend * e_extend + e_retract * e_retract) / 4);
  // Steady state: skip the first period (the start-up transient decays with
  // 1/ω_c = 9 ms) and average over the second.
  double sum = 0;
  int n = 0;
  double max_current = 0;
  for (const RigSample& s : r.samples) {
    max_current = std::max(max_current, std::abs(s.current));
    if (s.t < 0.5 || s.t >= 1.0) continue;
    ASSERT_TRUE(std::isfinite(s.x_ref));
    sum += (s.x - s.x_ref) * (s.x - s.x_ref);
    ++n;
  }
  ASSERT_GT(n, 900);  // 0.5 s at 0.5 ms
  const double rms = std::sqrt(sum / n);
  EXPECT_LT(rms, 1.15 * rms_expected) << "expected " << rms_expected << " m";
  EXPECT_GT(rms, 0.85 * rms_expected) << "expected " << rms_expected << " m";
  // The linear analysis holds only below current saturation.
  EXPECT_LT(max_current, hp.rated_current);
}

TEST(ActuatorRigTest, StepCurrentMovesPistonTheRightWay) {
  // docs/conventions.md: a positive current extends the piston.
  const HydraulicParams hp;
  for (double sign : {+1.0, -1.0}) {
    ChannelSchedule c;
    c.kind = ChannelSchedule::Kind::kConstant;
    c.value = sign * 0.3 * hp.rated_current;
    RigOptions opt;
    opt.duration = 0.02;
    const RigResult r = runActuatorRig(hp, OpenLoopSchedule(c, ChannelSchedule{}), opt);
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_GT(sign * (r.samples.back().x - r.samples.front().x), 0.005) << "sign " << sign;
  }
}

TEST(ActuatorRigTest, CsvHasHeaderAndOneRowPerSample) {
  const HydraulicParams hp;
  RigOptions opt;
  opt.duration = 0.005;
  const RigResult r = runActuatorRig(hp, OpenLoopSchedule{}, opt);
  ASSERT_TRUE(r.error.empty()) << r.error;
  const std::string csv = rigCsv(r.samples);
  EXPECT_EQ(csv.rfind("t,x,xdot,xddot,x_ref,current,", 0), 0u);
  size_t lines = 0;
  for (char ch : csv) lines += ch == '\n';
  EXPECT_EQ(lines, r.samples.size() + 1);
  // 0.5 ms output interval over 5 ms, both ends included.
  EXPECT_EQ(r.samples.size(), 11u);
}

}  // namespace
}  // namespace hoptune::sim
