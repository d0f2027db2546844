#include "controller/fsm_controller.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <random>
#include <set>
#include <vector>

#include "controller/four_bar.h"

// Counts every global allocation of this test program, so that a test can
// check that step() allocates nothing.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace hoptune::controller {
namespace {

constexpr double kPi = 3.141592653589793238462643383279;
// Tolerance for values the controller computes in closed form from the same
// inputs as the test (a few flops, O(1) magnitudes): 1e-12 is three orders
// above rounding and far below any formula error.
constexpr double kTol = 1e-12;

// The parameter set every test here uses, written out in full so that the
// hand-computed values below do not change when the defaults of FsmParams
// (a hand guess, to be tuned) change.
FsmParams testParams() {
  FsmParams p;
  p.k_p = 0.05;
  p.phi_d = -0.1;
  p.zdot_d = 0.3;
  p.i_c = 0.006;
  p.r_max = 0.50;
  p.k_f = 0.05;
  p.theta_b = 0.0;
  p.r_0 = 0.45;
  p.r_ret = 0.38;
  p.f_s = 3.0;
  p.f_r = 4.0;
  p.k_1 = 0.05;
  p.k_2 = 0.05;
  p.xdot_d = 1.0;
  p.stance_time_initial = 0.15;
  p.i1_max = 0.010;
  p.i2_max = 0.010;
  p.link_length = 0.18;
  p.sample_period = 0.0005;
  p.rate_cutoff_frequency = 50.0;
  p.bottom_min_time = 0.01;
  p.fall_z_min = 0.20;
  p.fall_phi_max = 0.6;
  p.fall_stance_max = 0.5;
  p.fall_flight_max = 1.0;
  return p;
}

// A reading of the robot in flight: hip at 0.5 m, body level (φ = 0 > φ_d),
// knee flexed by 1 rad, foot parallel to the thigh.
SensorReading flightReading() {
  SensorReading s;
  s.z = 0.5;
  s.phi = 0.0;
  s.q1 = 0.0;
  s.q2 = -1.0;
  s.q3 = -1.0;
  s.foot_switch = false;
  return s;
}

// Feeds readings at the controller's sample period, t_k = k T.
class Driver {
 public:
  explicit Driver(const FsmParams& params, Phase start = Phase::kSwing)
      : params(params), state(initialState(params, start)) {}

  CurrentCommand step() {
    reading.t = k * params.sample_period;
    ++k;
    return controller::step(reading, params, state);
  }
  // Steps n samples and returns the last command.
  CurrentCommand steps(int n) {
    CurrentCommand command;
    for (int i = 0; i < n; ++i) command = step();
    return command;
  }
  double now() const { return (k - 1) * params.sample_period; }

  FsmParams params;
  FsmState state;
  SensorReading reading = flightReading();
  long k = 0;
};

// Brings a driver from SWING to HOLD through td_pos.
void touchDownPositive(Driver& d) {
  d.steps(10);  // flight, estimator settles on a robot at rest
  d.reading.foot_switch = true;
  d.step();
  ASSERT_EQ(d.state.phase, Phase::kHold);
}

// Brings a driver from SWING to PITCH through td_neg.
void touchDownNegative(Driver& d) {
  d.steps(10);
  d.reading.phi = d.params.phi_d - 0.1;
  d.reading.foot_switch = true;
  d.step();
  ASSERT_EQ(d.state.phase, Phase::kPitch);
}

// Moves q3 at `rate` for n samples (q̇3 of the spring's stretch or release).
void moveAnkle(Driver& d, double rate, int n) {
  for (int i = 0; i < n; ++i) {
    d.reading.q3 += rate * d.params.sample_period;
    d.step();
  }
}

// Runs the spring through its bottom: q3 falls for 60 samples (30 ms, well
// past bottom_min_time), then rises until the `bottom` event or 200 samples.
void passBottom(Driver& d) {
  moveAnkle(d, -2.0, 60);
  for (int i = 0; i < 200 && d.state.last_event != Event::kBottom; ++i) {
    moveAnkle(d, 2.0, 1);
  }
}

// ---------------------------------------------------------------- basics

TEST(controller_fsm_controller, InitialState) {
  const FsmParams p = testParams();
  const FsmState s = initialState(p);
  EXPECT_EQ(s.phase, Phase::kSwing);
  EXPECT_EQ(s.last_event, Event::kNone);
  EXPECT_EQ(s.fall_reason, FallReason::kNone);
  EXPECT_FALSE(s.started);
  EXPECT_EQ(s.stance_time, p.stance_time_initial);
  EXPECT_FALSE(s.estimator.initialized);
  EXPECT_EQ(initialState(p, Phase::kHold).phase, Phase::kHold);
}

TEST(controller_fsm_controller, Names) {
  EXPECT_STREQ(toString(Phase::kHold), "HOLD");
  EXPECT_STREQ(toString(Phase::kPitch), "PITCH");
  EXPECT_STREQ(toString(Phase::kExtend), "EXTEND");
  EXPECT_STREQ(toString(Phase::kPose), "POSE");
  EXPECT_STREQ(toString(Phase::kSwing), "SWING");
  EXPECT_STREQ(toString(Phase::kFallen), "FALLEN");
  EXPECT_STREQ(toString(Event::kNone), "none");
  EXPECT_STREQ(toString(Event::kTdPos), "td_pos");
  EXPECT_STREQ(toString(Event::kTdNeg), "td_neg");
  EXPECT_STREQ(toString(Event::kPhiNeg), "phi_neg");
  EXPECT_STREQ(toString(Event::kBottom), "bottom");
  EXPECT_STREQ(toString(Event::kExtMax), "ext_max");
  EXPECT_STREQ(toString(Event::kLiftOff), "lift_off");
  EXPECT_STREQ(toString(Event::kFall), "fall");
  EXPECT_STREQ(toString(FallReason::kHipTooLow), "hip_too_low");
  EXPECT_STREQ(toString(FallReason::kNonFiniteSensor), "non_finite_sensor");
  EXPECT_TRUE(isStance(Phase::kHold));
  EXPECT_TRUE(isStance(Phase::kPose));
  EXPECT_FALSE(isStance(Phase::kSwing));
  EXPECT_FALSE(isStance(Phase::kFallen));
}

TEST(controller_fsm_controller, FirstSampleStartsTheInitialFlight) {
  Driver d{testParams()};
  d.reading.q1 = 0.2;
  d.reading.q2 = -0.8;
  d.step();
  EXPECT_TRUE(d.state.started);
  EXPECT_EQ(d.state.phase, Phase::kSwing);
  EXPECT_EQ(d.state.t_lift_off, 0.0);
  const VirtualLeg leg = idealForwardKinematics(LegJoints{0.2, -0.8}, 0.18);
  EXPECT_NEAR(d.state.theta_lift_off, leg.theta, kTol);
  EXPECT_NEAR(d.state.r_lift_off, leg.r, kTol);
  // ẋ = 0 at the first sample: θ_f = K_f (0 − ẋ_d) + θ_b, eq. (17).
  EXPECT_NEAR(d.state.theta_touchdown,
              -d.params.k_f * d.params.xdot_d + d.params.theta_b, kTol);
}

// ---------------------------------------------------- Table 2 transitions

TEST(controller_fsm_controller, TdPosGoesToHold) {
  Driver d{testParams()};
  d.steps(10);
  d.reading.foot_switch = true;
  d.reading.phi = d.params.phi_d + 1e-9;  // φ − φ_d > 0, just
  const CurrentCommand c = d.step();
  EXPECT_EQ(d.state.phase, Phase::kHold);
  EXPECT_EQ(d.state.last_event, Event::kTdPos);
  EXPECT_EQ(d.state.last_event_time, d.now());
  EXPECT_EQ(d.state.t_touchdown, d.now());
  EXPECT_EQ(c.i1, 0.0);  // HOLD: i1 = 0, i2 = 0
  EXPECT_EQ(c.i2, 0.0);
}

TEST(controller_fsm_controller, TdNegGoesToPitch) {
  Driver d{testParams()};
  d.steps(10);
  d.reading.foot_switch = true;
  d.reading.phi = d.params.phi_d;  // φ − φ_d = 0 ≤ 0
  d.step();
  EXPECT_EQ(d.state.phase, Phase::kPitch);
  EXPECT_EQ(d.state.last_event, Event::kTdNeg);
  EXPECT_EQ(d.state.t_touchdown, d.now());
}

TEST(controller_fsm_controller, NoTouchdownWithoutFootSwitch) {
  Driver d{testParams()};
  d.reading.phi = -0.3;
  d.steps(100);
  EXPECT_EQ(d.state.phase, Phase::kSwing);
  EXPECT_EQ(d.state.last_event, Event::kNone);
}

TEST(controller_fsm_controller, PhiNegGoesFromHoldToPitch) {
  Driver d{testParams()};
  touchDownPositive(d);
  d.reading.phi = d.params.phi_d + 0.01;
  d.steps(5);
  EXPECT_EQ(d.state.phase, Phase::kHold);
  d.reading.phi = d.params.phi_d;  // φ − φ_d ≤ 0
  d.step();
  EXPECT_EQ(d.state.phase, Phase::kPitch);
  EXPECT_EQ(d.state.last_event, Event::kPhiNeg);
}

TEST(controller_fsm_controller, BottomGoesFromPitchToExtend) {
  Driver d{testParams()};
  touchDownNegative(d);
  moveAnkle(d, -2.0, 60);
  EXPECT_EQ(d.state.phase, Phase::kPitch);
  EXPECT_TRUE(d.state.q3dot_was_negative);
  double previous_rate = d.state.estimator.rate.q3;
  for (int i = 0; i < 200 && d.state.phase == Phase::kPitch; ++i) {
    previous_rate = d.state.estimator.rate.q3;
    moveAnkle(d, 2.0, 1);
  }
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  EXPECT_EQ(d.state.last_event, Event::kBottom);
  // It fired on the first sample with estimated q̇3 ≥ 0.
  EXPECT_GE(d.state.estimator.rate.q3, 0.0);
  EXPECT_LT(previous_rate, 0.0);
}

TEST(controller_fsm_controller, BottomBeforePhiNegGoesFromHoldToExtend) {
  Driver d{testParams()};
  touchDownPositive(d);  // φ = 0 > φ_d throughout
  passBottom(d);
  EXPECT_EQ(d.state.phase, Phase::kExtend);
  EXPECT_EQ(d.state.last_event, Event::kBottom);
}

TEST(controller_fsm_controller, BottomNeedsTheSpringToStretchFirst) {
  // q̇3 = 0 ≥ 0 for the whole stance, but q3 never fell: no bottom.
  Driver d{testParams()};
  touchDownNegative(d);
  d.steps(400);
  EXPECT_EQ(d.state.phase, Phase::kPitch);
  EXPECT_FALSE(d.state.q3dot_was_negative);
}

TEST(controller_fsm_controller, BottomIgnoresRatesBeforeBottomMinTime) {
  // A q̇3 < 0 → ≥ 0 swing that is over within bottom_min_time (10 ms = 20
  // samples) after touchdown is the flight motion still in the filter.
  FsmParams p = testParams();
  Driver d{p};
  touchDownNegative(d);
  moveAnkle(d, -2.0, 4);
  moveAnkle(d, 20.0, 10);
  ASSERT_GT(d.state.estimator.rate.q3, 0.0);
  ASSERT_LT(d.now() - d.state.t_touchdown, p.bottom_min_time);
  d.steps(30);
  EXPECT_EQ(d.state.phase, Phase::kPitch);
  EXPECT_FALSE(d.state.q3dot_was_negative);
  // The real stretch afterwards is detected.
  passBottom(d);
  EXPECT_EQ(d.state.phase, Phase::kExtend);
}

TEST(controller_fsm_controller, ExtMaxOnLegLength) {
  Driver d{testParams()};
  touchDownNegative(d);
  passBottom(d);
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  // Ideal leg just short of r_max (the general FK sees the same r when
  // q3 = q2): no event.
  const double l = d.params.link_length;
  const auto joints_at = [&](double r) {
    return *idealInverseKinematics(VirtualLeg{r, 0.0}, l);
  };
  LegJoints q = joints_at(d.params.r_max - 1e-4);
  d.reading.q1 = q.q1;
  d.reading.q2 = q.q2;
  d.reading.q3 = q.q2;
  d.step();
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  // Ideal leg a little longer than r_max: ext_max. (The jump of q3 makes
  // q̇3 > 0, which does not matter in EXTEND; ż stays 0 ≤ ż_d.)
  q = joints_at(d.params.r_max + 1e-4);
  d.reading.q1 = q.q1;
  d.reading.q2 = q.q2;
  d.reading.q3 = q.q2;
  d.step();
  EXPECT_EQ(d.state.phase, Phase::kPose);
  EXPECT_EQ(d.state.last_event, Event::kExtMax);
}

TEST(controller_fsm_controller, ExtMaxUsesTheMeasuredLegWithActualQ3) {
  // (q1, q2) = (0, −0.9) gives an ideal leg of 0.4925 m < r_max, but with
  // q3 = q2 + 0.45 the foot points along thigh + shank and the actual
  // hip–toe distance is l (2 cos 0.45 + 1) = 0.504 m ≥ r_max.
  FsmParams p = testParams();
  const double q2 = -0.9;
  ASSERT_LT(idealForwardKinematics(LegJoints{0.0, q2}, p.link_length).r,
            p.r_max);
  ASSERT_GE(measuredVirtualLeg(0.0, q2, q2 + 0.45, p.link_length).r, p.r_max);
  Driver d{p};
  touchDownNegative(d);
  passBottom(d);
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  d.reading.q1 = 0.0;
  d.reading.q2 = q2;
  d.reading.q3 = q2 + 0.45;
  d.step();
  EXPECT_EQ(d.state.phase, Phase::kPose);
}

TEST(controller_fsm_controller, ExtMaxOnVerticalSpeed) {
  Driver d{testParams()};
  touchDownNegative(d);
  passBottom(d);
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  // The hip rises at 0.5 m/s > ż_d = 0.3 m/s; the event fires on the first
  // sample whose estimated ż exceeds ż_d.
  double previous_rate = 0.0;
  for (int i = 0; i < 200 && d.state.phase == Phase::kExtend; ++i) {
    previous_rate = d.state.estimator.rate.z;
    d.reading.z += 0.5 * d.params.sample_period;
    d.step();
  }
  ASSERT_EQ(d.state.phase, Phase::kPose);
  EXPECT_EQ(d.state.last_event, Event::kExtMax);
  EXPECT_GT(d.state.estimator.rate.z, d.params.zdot_d);
  EXPECT_LE(previous_rate, d.params.zdot_d);
}

TEST(controller_fsm_controller, ExtMaxComparesSpeedNotHeight) {
  // Table 2 prints "z − z_d > 0"; we use ż. A hip far above ż_d in metres
  // (z = 0.5 m > ż_d = 0.3) but at rest must not fire ext_max.
  Driver d{testParams()};
  touchDownNegative(d);
  passBottom(d);
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  d.steps(100);
  EXPECT_EQ(d.state.phase, Phase::kExtend);
}

TEST(controller_fsm_controller, LiftOffFromPoseRecordsLiftOffValues) {
  Driver d{testParams()};
  touchDownNegative(d);
  const double t_td = d.state.t_touchdown;
  passBottom(d);
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  d.reading.q1 = 0.0;
  d.reading.q2 = 0.0;  // straight leg, r = 0.54 ≥ r_max
  d.reading.q3 = 0.0;
  d.step();
  ASSERT_EQ(d.state.phase, Phase::kPose);
  d.steps(20);
  EXPECT_EQ(d.state.phase, Phase::kPose);  // POSE waits for the lift-off
  d.reading.q1 = -0.3;
  d.reading.q2 = -0.5;
  d.reading.q3 = -0.7;  // spring not at rest: the ideal leg is used anyway
  d.reading.foot_switch = false;
  d.step();
  EXPECT_EQ(d.state.phase, Phase::kSwing);
  EXPECT_EQ(d.state.last_event, Event::kLiftOff);
  EXPECT_EQ(d.state.t_lift_off, d.now());
  EXPECT_EQ(d.state.stance_time, d.now() - t_td);  // T_s, measured
  const VirtualLeg leg = idealForwardKinematics(LegJoints{-0.3, -0.5}, 0.18);
  EXPECT_NEAR(d.state.theta_lift_off, leg.theta, kTol);
  EXPECT_NEAR(d.state.r_lift_off, leg.r, kTol);
  EXPECT_NEAR(d.state.theta_touchdown,
              touchdownAngle(d.state.estimator.rate.x, d.state.stance_time,
                             d.params),
              kTol);
}

TEST(controller_fsm_controller, LiftOffFromEveryStancePhase) {
  // HOLD
  {
    Driver d{testParams()};
    touchDownPositive(d);
    d.reading.foot_switch = false;
    d.step();
    EXPECT_EQ(d.state.phase, Phase::kSwing);
    EXPECT_EQ(d.state.last_event, Event::kLiftOff);
  }
  // PITCH
  {
    Driver d{testParams()};
    touchDownNegative(d);
    d.reading.foot_switch = false;
    d.step();
    EXPECT_EQ(d.state.phase, Phase::kSwing);
    EXPECT_EQ(d.state.last_event, Event::kLiftOff);
  }
  // EXTEND
  {
    Driver d{testParams()};
    touchDownNegative(d);
    passBottom(d);
    ASSERT_EQ(d.state.phase, Phase::kExtend);
    d.reading.foot_switch = false;
    d.step();
    EXPECT_EQ(d.state.phase, Phase::kSwing);
    EXPECT_EQ(d.state.last_event, Event::kLiftOff);
  }
}

TEST(controller_fsm_controller, LiftOffHasPriorityOverOtherEvents) {
  // In HOLD with φ ≤ φ_d and sw = 0 both phi_neg and lift_off hold.
  Driver d{testParams()};
  touchDownPositive(d);
  d.reading.phi = d.params.phi_d - 0.05;
  d.reading.foot_switch = false;
  d.step();
  EXPECT_EQ(d.state.phase, Phase::kSwing);
  EXPECT_EQ(d.state.last_event, Event::kLiftOff);
}

TEST(controller_fsm_controller, FullStrideVisitsTable2InOrder) {
  Driver d{testParams()};
  std::vector<Event> events;
  const auto record = [&] {
    if (d.state.last_event_time == d.now() &&
        (events.empty() || d.state.last_event != events.back())) {
      events.push_back(d.state.last_event);
    }
  };
  d.steps(10);
  d.reading.foot_switch = true;  // td_pos (φ = 0 > φ_d)
  d.step();
  record();
  d.reading.phi = -0.15;  // phi_neg
  d.step();
  record();
  for (int i = 0; i < 60; ++i) {
    moveAnkle(d, -2.0, 1);
    record();
  }
  for (int i = 0; i < 60; ++i) {  // bottom
    moveAnkle(d, 2.0, 1);
    record();
  }
  for (int i = 0; i < 100; ++i) {  // ext_max on ż
    d.reading.z += 1.0 * d.params.sample_period;
    d.step();
    record();
  }
  d.reading.foot_switch = false;  // lift_off
  d.step();
  record();
  const std::vector<Event> expected = {Event::kTdPos, Event::kPhiNeg,
                                       Event::kBottom, Event::kExtMax,
                                       Event::kLiftOff};
  EXPECT_EQ(events, expected);
  EXPECT_EQ(d.state.phase, Phase::kSwing);
}

// ---------------------------------------------------------- control laws

TEST(controller_fsm_controller, PitchLaw) {
  Driver d{testParams()};
  touchDownNegative(d);  // φ = φ_d − 0.1
  CurrentCommand c = d.step();
  // −K_p (φ − φ_d) = −0.05 · (−0.1) = 0.005 A; i2 = 0.
  EXPECT_NEAR(c.i1, 0.005, kTol);
  EXPECT_EQ(c.i2, 0.0);
  // Table 2 applies the law in PITCH for φ > φ_d too (no eq. (15) switch).
  d.reading.phi = d.params.phi_d + 0.04;
  c = d.step();
  EXPECT_NEAR(c.i1, -0.002, kTol);
}

TEST(controller_fsm_controller, ExtendLawIsEquation15And16) {
  Driver d{testParams()};
  touchDownNegative(d);
  passBottom(d);
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  d.reading.phi = d.params.phi_d - 0.06;  // φ ≤ φ_d: i1 = −K_p (φ − φ_d)
  CurrentCommand c = d.step();
  EXPECT_NEAR(c.i1, 0.003, kTol);
  EXPECT_EQ(c.i2, d.params.i_c);
  d.reading.phi = d.params.phi_d + 0.06;  // φ > φ_d: i1 = 0
  c = d.step();
  EXPECT_EQ(c.i1, 0.0);
  EXPECT_EQ(c.i2, d.params.i_c);
}

TEST(controller_fsm_controller, HoldAndPoseCommandNothing) {
  Driver d{testParams()};
  touchDownPositive(d);
  d.reading.phi = 0.3;
  CurrentCommand c = d.step();
  EXPECT_EQ(c.i1, 0.0);
  EXPECT_EQ(c.i2, 0.0);
  d.reading.phi = -0.15;
  passBottom(d);
  d.reading.q2 = 0.0;
  d.reading.q3 = 0.0;
  d.step();
  ASSERT_EQ(d.state.phase, Phase::kPose);
  c = d.step();
  EXPECT_EQ(c.i1, 0.0);
  EXPECT_EQ(c.i2, 0.0);
}

TEST(controller_fsm_controller, TouchdownAngleHandValues) {
  FsmParams p = testParams();  // r_0 = 0.45, K_f = 0.05, ẋ_d = 1, θ_b = 0
  // ẋ = ẋ_d: θ_f = θ* = asin(1 · 0.15 / 0.9) = asin(1/6).
  EXPECT_NEAR(touchdownAngle(1.0, 0.15, p), 0.16744807921968932, kTol);
  // ẋ = 1.2: asin(0.2) + 0.05 · 0.2.
  EXPECT_NEAR(touchdownAngle(1.2, 0.15, p), 0.21135792079033078, kTol);
  // θ_b adds.
  p.theta_b = 0.02;
  EXPECT_NEAR(touchdownAngle(1.0, 0.15, p), 0.16744807921968932 + 0.02, kTol);
  // A huge speed clamps the asin argument at 1: θ* = π/2.
  p.theta_b = 0.0;
  EXPECT_NEAR(touchdownAngle(100.0, 0.15, p), kPi / 2 + 0.05 * 99.0, kTol);
  EXPECT_NEAR(touchdownAngle(-100.0, 0.15, p), -kPi / 2 - 0.05 * 101.0, kTol);
}

TEST(controller_fsm_controller, TouchdownAngleAtLiftOffUsesEstimatedSpeedAndStanceTime) {
  // 300 samples of stance (T_s = 0.15 s) with the hip moving at 1.2 m/s;
  // the estimator has converged (error a^300 ≈ 1e-20), so eq. (17)–(18)
  // give asin(1.2 · 0.15 / 0.9) + 0.05 · 0.2 up to the ramp rounding of
  // the rate estimator (< 1e-10, see rate_estimator_test).
  Driver d{testParams()};
  const auto advance = [&](int n) {
    for (int i = 0; i < n; ++i) {
      d.reading.x = 1.2 * d.k * d.params.sample_period;
      d.step();
    }
  };
  advance(100);
  d.reading.foot_switch = true;
  d.reading.phi = -0.15;
  advance(1);
  ASSERT_EQ(d.state.phase, Phase::kPitch);
  advance(299);
  d.reading.foot_switch = false;
  advance(1);
  ASSERT_EQ(d.state.phase, Phase::kSwing);
  // T_s = 400 T − 100 T in doubles: rounding ~1e-17 s.
  EXPECT_NEAR(d.state.stance_time, 0.15, 1e-12);
  EXPECT_NEAR(d.state.theta_touchdown, 0.21135792079033078, 1e-9);
}

TEST(controller_fsm_controller, InitialStanceTimeIsUsedBeforeTheFirstStance) {
  FsmParams p = testParams();
  p.stance_time_initial = 0.3;
  Driver d{p};
  d.step();
  // ẋ = 0 at the first sample, so θ* = 0 whatever T_s; check T_s itself.
  EXPECT_EQ(d.state.stance_time, 0.3);
}

TEST(controller_fsm_controller, SwingReferenceHandValues) {
  // eq. (19), θ_lo = −0.3, θ_f = 0.2, f_s = 3 Hz.
  EXPECT_NEAR(swingAngleReference(0.0, -0.3, 0.2, 3.0), -0.3, kTol);
  EXPECT_NEAR(swingAngleReference(0.05, -0.3, 0.2, 3.0), -0.19694631307311827,
              kTol);
  EXPECT_NEAR(swingAngleReference(1.0 / 6.0, -0.3, 0.2, 3.0), 0.2, kTol);
  EXPECT_EQ(swingAngleReference(0.5, -0.3, 0.2, 3.0), 0.2);  // held at θ_f
  // eq. (20) corrected, r_lo = 0.5, r_ret = 0.38, r_0 = 0.45, f_r = 4 Hz.
  EXPECT_NEAR(legLengthReference(0.0, 0.5, 0.38, 0.45, 4.0), 0.5, kTol);
  EXPECT_NEAR(legLengthReference(0.05, 0.5, 0.38, 0.45, 4.0),
              0.4485410196624968, kTol);
  // Mid-flight: r_ret − (r_lo − r_0)/2 = 0.38 − 0.025.
  EXPECT_NEAR(legLengthReference(0.125, 0.5, 0.38, 0.45, 4.0), 0.355, kTol);
  EXPECT_NEAR(legLengthReference(0.25, 0.5, 0.38, 0.45, 4.0), 0.45, kTol);
  EXPECT_EQ(legLengthReference(0.4, 0.5, 0.38, 0.45, 4.0), 0.45);  // held
  // The printed eq. (20) would give r_0 at t = 0 instead of r_lo:
  // (r_lo + r_ret)/2 + (r_lo − r_ret)/2 − (r_lo − r_0) = r_0. Ours does not.
  EXPECT_GT(std::abs(legLengthReference(0.0, 0.5, 0.38, 0.45, 4.0) - 0.45),
            0.01);
}

TEST(controller_fsm_controller, SwingLawHandValues) {
  FsmParams p = testParams();
  p.k_1 = 0.02;  // small enough that nothing saturates
  p.k_2 = 0.02;
  FsmState state = initialState(p);
  state.started = true;
  state.t_previous = 0.99;
  state.t_lift_off = 1.0;
  state.theta_lift_off = -0.3;
  state.r_lift_off = 0.5;
  state.theta_touchdown = 0.2;
  SensorReading s = flightReading();
  s.t = 1.05;
  s.q1 = 0.1;
  s.q2 = -1.0;
  const CurrentCommand c = step(s, p, state);
  ASSERT_EQ(state.phase, Phase::kSwing);
  // θ̄ = −0.196946…, r̄ = 0.448541… (above); IK by hand:
  // q̄2 = −acos(((r̄/l)² − 5)/4), q̄1 = −θ̄ + atan2(sin q̄2, 2 + cos q̄2).
  const double q1_ref = -0.19557001007175717;
  const double q2_ref = -1.2636029293298614;
  EXPECT_NEAR(c.i1, -0.02 * (0.1 - q1_ref), kTol);   // eq. (21)
  EXPECT_NEAR(c.i2, -0.02 * (-1.0 - q2_ref), kTol);  // eq. (22)
}

TEST(controller_fsm_controller, SwingStartsWithoutAJumpAndEndsAtTheTarget) {
  FsmParams p = testParams();
  p.k_1 = 0.01;  // small enough that the final command does not saturate
  p.k_2 = 0.01;
  Driver d{p};
  touchDownNegative(d);
  d.reading.q1 = 0.25;
  d.reading.q2 = -0.7;
  d.reading.foot_switch = false;
  const CurrentCommand c0 = d.step();
  ASSERT_EQ(d.state.phase, Phase::kSwing);
  // q̄ = IK(FK(q)) = q at lift-off; the error is IK rounding (~1e-15 rad)
  // times K ≤ 1 A/rad.
  EXPECT_NEAR(c0.i1, 0.0, kTol);
  EXPECT_NEAR(c0.i2, 0.0, kTol);
  // After 1/(2 f_s) and 1/f_r the reference is IK(r_0, θ_f).
  const double t_end = std::max(1.0 / (2.0 * p.f_s), 1.0 / p.f_r);
  const long n = static_cast<long>(std::ceil(t_end / p.sample_period)) + 2;
  const CurrentCommand c = d.steps(static_cast<int>(n));
  const LegJoints q_ref = *idealInverseKinematics(
      VirtualLeg{p.r_0, d.state.theta_touchdown}, p.link_length);
  EXPECT_NEAR(c.i1, -p.k_1 * (0.25 - q_ref.q1), kTol);
  EXPECT_NEAR(c.i2, -p.k_2 * (-0.7 - q_ref.q2), kTol);
}

TEST(controller_fsm_controller, SwingReferenceIsClampedToTheReach) {
  // r_lo = 3 l and r_ret = r_0 = l: the corrected eq. (20) dips to
  // l − (3l − l)/2 = 0 mid-flight, below the reach; the IK then works on
  // r = l (knee fully folded, q̄2 = −π).
  FsmParams p = testParams();
  p.r_ret = p.link_length;
  p.r_0 = p.link_length;
  ASSERT_NO_THROW(validate(p));
  FsmState state = initialState(p);
  state.started = true;
  state.t_previous = -0.001;
  state.t_lift_off = 0.0;
  state.r_lift_off = 3.0 * p.link_length;
  SensorReading s = flightReading();
  s.t = 0.5 / p.f_r;
  s.q2 = -3.0;
  const CurrentCommand c = step(s, p, state);
  ASSERT_EQ(state.phase, Phase::kSwing);
  EXPECT_NEAR(c.i2, -p.k_2 * (-3.0 + kPi), kTol);
}

TEST(controller_fsm_controller, CommandsAreSaturated) {
  FsmParams p = testParams();
  p.k_p = 1.0;
  p.i_c = 0.01;
  p.i1_max = 0.004;
  p.i2_max = 0.005;
  Driver d{p};
  touchDownNegative(d);
  d.reading.phi = -0.5;  // −K_p (φ − φ_d) = 0.4 A ≫ i1_max
  EXPECT_EQ(d.step().i1, 0.004);
  d.reading.phi = 0.3;  // −0.4 A
  EXPECT_EQ(d.step().i1, -0.004);
  d.reading.phi = -0.15;
  passBottom(d);
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  EXPECT_EQ(d.step().i2, 0.005);  // i_c = 0.01 > i2_max
  // SWING: a large gain saturates both joints.
  FsmParams q = testParams();
  q.k_1 = 1.0;
  q.k_2 = 1.0;
  Driver s{q};
  s.reading.q1 = 0.8;
  s.steps(1);  // lift-off values taken here
  s.reading.q1 = -0.8;
  s.reading.q2 = -2.0;
  const CurrentCommand c = s.step();
  EXPECT_EQ(std::abs(c.i1), q.i1_max);
  EXPECT_EQ(std::abs(c.i2), q.i2_max);
}

// ------------------------------------------------------------- FALLEN

void expectFallen(const Driver& d, FallReason reason, const CurrentCommand& c) {
  EXPECT_EQ(d.state.phase, Phase::kFallen);
  EXPECT_EQ(d.state.fall_reason, reason)
      << toString(d.state.fall_reason) << " vs " << toString(reason);
  EXPECT_EQ(d.state.last_event, Event::kFall);
  EXPECT_EQ(c.i1, 0.0);
  EXPECT_EQ(c.i2, 0.0);
}

TEST(controller_fsm_controller, FallsWhenHipTooLow) {
  Driver d{testParams()};
  d.steps(10);
  d.reading.z = d.params.fall_z_min;  // not below: still fine
  d.step();
  EXPECT_EQ(d.state.phase, Phase::kSwing);
  d.reading.z = d.params.fall_z_min - 1e-6;
  expectFallen(d, FallReason::kHipTooLow, d.step());
}

TEST(controller_fsm_controller, FallsWhenPitchTooLarge) {
  for (const double sign : {1.0, -1.0}) {
    Driver d{testParams()};
    touchDownPositive(d);
    d.reading.phi = sign * d.params.fall_phi_max;  // at the limit: fine
    d.step();
    EXPECT_NE(d.state.phase, Phase::kFallen);
    d.reading.phi = sign * (d.params.fall_phi_max + 1e-6);
    expectFallen(d, FallReason::kPitchTooLarge, d.step());
  }
}

TEST(controller_fsm_controller, FallsWhenStanceTooLong) {
  Driver d{testParams()};
  touchDownNegative(d);
  const long k_td = d.k - 1;
  while (d.state.phase != Phase::kFallen && d.k < 10000) d.step();
  expectFallen(d, FallReason::kStanceTooLong, CurrentCommand{});
  // fall_stance_max = 0.5 s = 1000 samples; the first sample with
  // t − t_td > 0.5 is the 1001st (1000th if k T rounds up).
  const long samples = (d.k - 1) - k_td;
  EXPECT_GE(samples, 1000);
  EXPECT_LE(samples, 1001);
}

TEST(controller_fsm_controller, FallsWhenFlightTooLong) {
  Driver d{testParams()};  // SWING from the first sample, t_lo = 0
  while (d.state.phase != Phase::kFallen && d.k < 10000) d.step();
  expectFallen(d, FallReason::kFlightTooLong, CurrentCommand{});
  // fall_flight_max = 1 s = 2000 samples (± one sample of rounding).
  EXPECT_GE(d.k - 1, 2000);
  EXPECT_LE(d.k - 1, 2001);
}

TEST(controller_fsm_controller, FallsOnNonFiniteSensorValues) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  double SensorReading::*fields[] = {&SensorReading::x,  &SensorReading::z,
                                     &SensorReading::phi, &SensorReading::q1,
                                     &SensorReading::q2, &SensorReading::q3};
  for (const double value : bad) {
    for (double SensorReading::*field : fields) {
      Driver d{testParams()};
      d.steps(5);
      d.reading.*field = value;
      const CurrentCommand c = d.step();
      expectFallen(d, FallReason::kNonFiniteSensor, c);
      // The bad value never reached the filter memory.
      EXPECT_TRUE(std::isfinite(d.state.estimator.previous.x));
      EXPECT_TRUE(std::isfinite(d.state.estimator.rate.q3));
    }
    // Time stamp.
    FsmParams p = testParams();
    FsmState state = initialState(p);
    SensorReading s = flightReading();
    s.t = value;
    const CurrentCommand c = step(s, p, state);
    EXPECT_EQ(state.phase, Phase::kFallen);
    EXPECT_EQ(state.fall_reason, FallReason::kNonFiniteSensor);
    EXPECT_EQ(c.i1, 0.0);
  }
}

TEST(controller_fsm_controller, FallsWhenTimeDoesNotIncrease) {
  FsmParams p = testParams();
  FsmState state = initialState(p);
  SensorReading s = flightReading();
  s.t = 0.1;
  step(s, p, state);
  ASSERT_EQ(state.phase, Phase::kSwing);
  const CurrentCommand c = step(s, p, state);  // same time stamp
  EXPECT_EQ(state.phase, Phase::kFallen);
  EXPECT_EQ(state.fall_reason, FallReason::kTimeNotIncreasing);
  EXPECT_EQ(c.i1, 0.0);
  EXPECT_EQ(c.i2, 0.0);
}

TEST(controller_fsm_controller, FallenIsLatched) {
  Driver d{testParams()};
  touchDownNegative(d);
  d.reading.z = 0.1;
  d.step();
  ASSERT_EQ(d.state.phase, Phase::kFallen);
  const FsmState frozen = d.state;
  // Perfectly good readings, touchdowns and lift-offs change nothing.
  d.reading = flightReading();
  for (int i = 0; i < 100; ++i) {
    d.reading.foot_switch = (i % 2) == 0;
    const CurrentCommand c = d.step();
    EXPECT_EQ(c.i1, 0.0);
    EXPECT_EQ(c.i2, 0.0);
  }
  EXPECT_EQ(d.state.phase, Phase::kFallen);
  EXPECT_EQ(d.state.fall_reason, FallReason::kHipTooLow);
  EXPECT_EQ(d.state.last_event_time, frozen.last_event_time);
  EXPECT_EQ(d.state.t_previous, frozen.t_previous);
}

TEST(controller_fsm_controller, StartingFallenCommandsNothing) {
  FsmParams p = testParams();
  FsmState state = initialState(p, Phase::kFallen);
  const CurrentCommand c = step(flightReading(), p, state);
  EXPECT_EQ(state.phase, Phase::kFallen);
  EXPECT_EQ(state.fall_reason, FallReason::kNone);
  EXPECT_EQ(c.i1, 0.0);
  EXPECT_EQ(c.i2, 0.0);
}

TEST(controller_fsm_controller, UnvalidatedParametersCannotProduceNonFiniteCurrents) {
  // step() does not validate, but a NaN gain must still end in the safe
  // state rather than in a NaN current.
  FsmParams p = testParams();
  p.k_1 = std::numeric_limits<double>::quiet_NaN();
  FsmState state = initialState(p);
  const CurrentCommand c = step(flightReading(), p, state);
  EXPECT_EQ(state.phase, Phase::kFallen);
  EXPECT_EQ(state.fall_reason, FallReason::kInvalidCommand);
  EXPECT_EQ(c.i1, 0.0);
  EXPECT_EQ(c.i2, 0.0);
}

// ----------------------------------------------- determinism, allocation

// A synthetic hopping pattern: 0.3 s flight then 0.2 s stance, in which the
// hip dips 5 cm, the body pitches down past φ_d, the spring stretches and
// releases (q3), with uniform encoder noise of ±`noise` from a seeded
// engine (the raw mt19937_64 sequence is fixed by the standard).
class StrideGenerator {
 public:
  explicit StrideGenerator(double noise) : noise_(noise), engine_(20240601) {}

  SensorReading sample(long k) {
    constexpr double kT = 0.0005, kFlight = 0.3, kStance = 0.2;
    const double t = k * kT;
    const double tau = std::fmod(t, kFlight + kStance);
    SensorReading s;
    s.t = t;
    s.x = 1.0 * t + jitter();
    s.q1 = 0.1 * std::sin(2.0 * kPi * t / (kFlight + kStance)) + jitter();
    s.q2 = -1.0 + jitter();
    if (tau < kFlight) {
      const double u = std::sin(kPi * tau / kFlight);
      s.foot_switch = false;
      s.z = 0.45 + 0.1 * u + jitter();
      s.phi = -0.05 + jitter();
      s.q3 = s.q2 + jitter();
    } else {
      const double u = std::sin(kPi * (tau - kFlight) / kStance);
      s.foot_switch = true;
      s.z = 0.45 - 0.05 * u + jitter();
      s.phi = -0.05 - 0.15 * u + jitter();
      s.q3 = -1.0 - 0.3 * u + jitter();
    }
    return s;
  }

 private:
  double jitter() {
    const double unit = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    return noise_ * (2.0 * unit - 1.0);
  }
  double noise_;
  std::mt19937_64 engine_;
};

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool sameState(const FsmState& a, const FsmState& b) {
  const auto same = [](const SensorChannels& x, const SensorChannels& y) {
    return sameBits(x.x, y.x) && sameBits(x.z, y.z) && sameBits(x.phi, y.phi) &&
           sameBits(x.q1, y.q1) && sameBits(x.q2, y.q2) && sameBits(x.q3, y.q3);
  };
  return a.phase == b.phase && a.last_event == b.last_event &&
         sameBits(a.last_event_time, b.last_event_time) &&
         a.fall_reason == b.fall_reason && a.started == b.started &&
         sameBits(a.t_previous, b.t_previous) &&
         sameBits(a.t_touchdown, b.t_touchdown) &&
         sameBits(a.t_lift_off, b.t_lift_off) &&
         sameBits(a.theta_lift_off, b.theta_lift_off) &&
         sameBits(a.r_lift_off, b.r_lift_off) &&
         sameBits(a.theta_touchdown, b.theta_touchdown) &&
         sameBits(a.stance_time, b.stance_time) &&
         a.q3dot_was_negative == b.q3dot_was_negative &&
         a.estimator.initialized == b.estimator.initialized &&
         same(a.estimator.previous, b.estimator.previous) &&
         same(a.estimator.rate, b.estimator.rate);
}

TEST(controller_fsm_controller, SyntheticStridesRunTheWholeCycle) {
  // Noise-free strides: every stride must go through all five Table 2
  // states and never fall.
  FsmParams p = testParams();
  FsmState state = initialState(p);
  StrideGenerator gen(0.0);
  std::set<Phase> visited;
  int lift_offs = 0;
  for (long k = 0; k < 10 * 1000 + 10; ++k) {  // ten strides of 0.5 s
    step(gen.sample(k), p, state);
    visited.insert(state.phase);
    if (state.last_event == Event::kLiftOff && state.last_event_time == k * 0.0005) {
      ++lift_offs;
    }
  }
  EXPECT_NE(state.phase, Phase::kFallen) << toString(state.fall_reason);
  EXPECT_EQ(visited, (std::set<Phase>{Phase::kHold, Phase::kPitch, Phase::kExtend,
                                      Phase::kPose, Phase::kSwing}));
  EXPECT_EQ(lift_offs, 10);
}

TEST(controller_fsm_controller, DeterministicBitForBit) {
  FsmParams p = testParams();
  const long n = 20000;  // 10 s, 20 strides
  std::vector<SensorReading> input;
  StrideGenerator gen(1e-4);
  for (long k = 0; k < n; ++k) input.push_back(gen.sample(k));

  FsmState a = initialState(p), b = initialState(p), c = initialState(p);
  std::vector<CurrentCommand> out_a;
  for (const SensorReading& s : input) out_a.push_back(step(s, p, a));
  // b and c interleaved: no state may leak from one controller to another.
  for (long k = 0; k < n; ++k) {
    const CurrentCommand cb = step(input[k], p, b);
    const CurrentCommand cc = step(input[k], p, c);
    ASSERT_TRUE(sameBits(cb.i1, out_a[k].i1) && sameBits(cb.i2, out_a[k].i2))
        << "k=" << k;
    ASSERT_TRUE(sameBits(cc.i1, out_a[k].i1) && sameBits(cc.i2, out_a[k].i2))
        << "k=" << k;
  }
  EXPECT_TRUE(sameState(a, b));
  EXPECT_TRUE(sameState(a, c));
  EXPECT_NE(a.phase, Phase::kFallen) << toString(a.fall_reason);
}

TEST(controller_fsm_controller, StepDoesNotAllocate) {
  FsmParams p = testParams();
  FsmState state = initialState(p);
  StrideGenerator gen(1e-4);
  std::vector<SensorReading> input;
  for (long k = 0; k < 4000; ++k) input.push_back(gen.sample(k));
  CurrentCommand sink;
  const long before = g_allocations.load();
  for (const SensorReading& s : input) {
    const CurrentCommand c = step(s, p, state);
    sink.i1 += c.i1;
    sink.i2 += c.i2;
  }
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sink.i1 + sink.i2));
  // The counter works: a vector allocates.
  std::vector<double> probe(10);
  EXPECT_GT(g_allocations.load(), after);
}

// ---------------------------------------------------- extensions (ours)

// All extensions on, for the allocation and determinism checks.
FsmParams extensionParams() {
  FsmParams p = testParams();
  p.touchdown_frame_world = 1.0;
  p.k_d = 0.002;
  p.pitch_two_sided = 1.0;
  p.hold_attitude = 1.0;
  p.ext_end_on_phidot = 1.0;
  p.phidot_ext = -0.5;
  p.k_neutral = 0.5;
  p.switch_debounce_time = 0.01;
  return p;
}

TEST(controller_fsm_controller, AttitudeCommandHandValues) {
  FsmParams p = testParams();  // K_p = 0.05, φ_d = −0.1
  p.k_d = 0.02;
  // φ − φ_d = 0.2, φ̇ = 1: −0.05 · 0.2 − 0.02 · 1 = −0.03 A (two-sided).
  EXPECT_NEAR(attitudeCommand(0.1, 1.0, false, p), -0.03, kTol);
  // One-sided (eq. (15)) and φ > φ_d: 0, whatever φ̇.
  EXPECT_EQ(attitudeCommand(0.1, 1.0, true, p), 0.0);
  EXPECT_EQ(attitudeCommand(0.1, -1.0, true, p), 0.0);
  // φ − φ_d = −0.2, φ̇ = −0.5: 0.01 + 0.01 = 0.02 A, one- or two-sided.
  EXPECT_NEAR(attitudeCommand(-0.3, -0.5, true, p), 0.02, kTol);
  EXPECT_NEAR(attitudeCommand(-0.3, -0.5, false, p), 0.02, kTol);
  // φ = φ_d: eq. (15) acts (φ ≤ φ_d), only the damping remains.
  EXPECT_NEAR(attitudeCommand(-0.1, 0.25, true, p), -0.005, kTol);
}

TEST(controller_fsm_controller, AttitudeCommandDefaultsAreThePapersLaws) {
  const FsmParams p = testParams();  // K_d = 0 (default)
  for (double phi : {-0.4, -0.1, -0.05, 0.0, 0.3}) {
    for (double rate : {-3.0, 0.0, 2.0}) {
      const double e = phi - p.phi_d;
      EXPECT_EQ(attitudeCommand(phi, rate, false, p), -p.k_p * e);
      EXPECT_EQ(attitudeCommand(phi, rate, true, p),
                e <= 0.0 ? -p.k_p * e : 0.0);
    }
  }
}

// Turns the body at `rate` for n samples; returns the last command.
CurrentCommand turnBody(Driver& d, double rate, int n) {
  CurrentCommand c;
  for (int i = 0; i < n; ++i) {
    d.reading.phi += rate * d.params.sample_period;
    c = d.step();
  }
  return c;
}

TEST(controller_fsm_controller, PitchLawWithRateDamping) {
  FsmParams p = testParams();
  p.k_d = 0.002;
  Driver d{p};
  touchDownNegative(d);  // φ = φ_d − 0.1
  const CurrentCommand c = turnBody(d, 1.0, 150);
  ASSERT_EQ(d.state.phase, Phase::kPitch);
  // φ̇ estimate after 150 samples of a 1 rad/s ramp (and the touchdown step
  // of φ before it), both transients decayed like a^150 ≈ 6e-11.
  EXPECT_NEAR(d.state.estimator.rate.phi, 1.0, 1e-8);
  // φ = φ_d − 0.1 + 0.075: −0.05 · (−0.025) − 0.002 · 1 = −0.00075 A.
  EXPECT_NEAR(c.i1, -0.00075, 1e-10);
  EXPECT_NEAR(c.i1,
              -p.k_p * (d.reading.phi - p.phi_d) -
                  p.k_d * d.state.estimator.rate.phi,
              kTol);
  EXPECT_EQ(c.i2, 0.0);
}

TEST(controller_fsm_controller, PitchLawDefaultIgnoresTheRate) {
  Driver d{testParams()};  // K_d = 0
  touchDownNegative(d);
  const CurrentCommand c = turnBody(d, 1.0, 100);
  ASSERT_EQ(d.state.phase, Phase::kPitch);
  EXPECT_EQ(c.i1, -d.params.k_p * (d.reading.phi - d.params.phi_d));
}

TEST(controller_fsm_controller, TwoSidedExtendLaw) {
  FsmParams p = testParams();
  p.pitch_two_sided = 1.0;
  Driver d{p};
  touchDownNegative(d);
  passBottom(d);
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  d.reading.phi = p.phi_d + 0.06;  // φ > φ_d: now −K_p (φ − φ_d) = −0.003 A
  CurrentCommand c = d.step();
  EXPECT_NEAR(c.i1, -0.003, kTol);
  EXPECT_EQ(c.i2, p.i_c);
  d.reading.phi = p.phi_d - 0.06;  // φ ≤ φ_d: as eq. (15), 0.003 A
  c = d.step();
  EXPECT_NEAR(c.i1, 0.003, kTol);
}

TEST(controller_fsm_controller, OneSidedExtendLawWithRateDamping) {
  FsmParams p = testParams();
  p.k_d = 0.002;
  Driver d{p};
  touchDownNegative(d);
  passBottom(d);
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  d.reading.phi = p.phi_d - 0.06;
  CurrentCommand c = turnBody(d, -1.0, 100);  // φ̇ → −1 rad/s, φ ≤ φ_d
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  // −0.05 · (−0.06 − 0.05) − 0.002 · (−1) = 0.0055 + 0.002 = 0.0075 A.
  EXPECT_NEAR(c.i1, 0.0075, 1e-8);
  d.reading.phi = p.phi_d + 0.06;  // φ > φ_d: eq. (15) switch, i1 = 0
  c = d.step();
  EXPECT_EQ(c.i1, 0.0);
}

TEST(controller_fsm_controller, HoldAttitudeExtension) {
  FsmParams p = testParams();
  p.hold_attitude = 1.0;
  Driver d{p};
  touchDownPositive(d);  // φ = 0 > φ_d
  const CurrentCommand c = d.step();
  ASSERT_EQ(d.state.phase, Phase::kHold);
  // −K_p (φ − φ_d) = −0.05 · 0.1 = −0.005 A (Table 2's HOLD: 0).
  EXPECT_NEAR(c.i1, -0.005, kTol);
  EXPECT_EQ(c.i2, 0.0);
}

TEST(controller_fsm_controller, ExtMaxOnPitchRateExtension) {
  FsmParams p = testParams();
  p.ext_end_on_phidot = 1.0;
  p.phidot_ext = -0.5;
  Driver d{p};
  touchDownNegative(d);
  passBottom(d);
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  // ż = 0.5 m/s > ż_d no longer ends the thrust.
  for (int i = 0; i < 100; ++i) {
    d.reading.z += 0.5 * p.sample_period;
    d.step();
  }
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  // φ̇ = −1 rad/s: fires on the first sample with estimated φ̇ ≤ −0.5.
  double previous_rate = 0.0;
  for (int i = 0; i < 200 && d.state.phase == Phase::kExtend; ++i) {
    previous_rate = d.state.estimator.rate.phi;
    d.reading.phi -= 1.0 * p.sample_period;
    d.step();
  }
  ASSERT_EQ(d.state.phase, Phase::kPose);
  EXPECT_EQ(d.state.last_event, Event::kExtMax);
  EXPECT_LE(d.state.estimator.rate.phi, -0.5);
  EXPECT_GT(previous_rate, -0.5);
}

TEST(controller_fsm_controller, ExtMaxOnPitchRateKeepsTheLegLengthGuard) {
  FsmParams p = testParams();
  p.ext_end_on_phidot = 1.0;
  p.phidot_ext = -0.5;
  Driver d{p};
  touchDownNegative(d);
  passBottom(d);
  ASSERT_EQ(d.state.phase, Phase::kExtend);
  d.reading.q2 = 0.0;  // straight leg, r = 3 l = 0.54 ≥ r_max
  d.reading.q3 = 0.0;
  d.step();
  EXPECT_EQ(d.state.phase, Phase::kPose);
  EXPECT_EQ(d.state.last_event, Event::kExtMax);
}

TEST(controller_fsm_controller, NeutralAngleGainExtension) {
  FsmParams p = testParams();  // r_0 = 0.45, K_f = 0.05, ẋ_d = 1, θ_b = 0
  p.theta_b = 0.1;
  // Default k_n = 1: eq. (17)–(18), asin(1.5 · 0.15 / 0.9) + 0.05 · 0.5 + 0.1.
  EXPECT_NEAR(touchdownAngle(1.5, 0.15, p), std::asin(0.25) + 0.125, kTol);
  EXPECT_EQ(touchdownAngle(1.5, 0.15, p),
            std::asin(1.5 * 0.15 / (2.0 * 0.45)) + 0.05 * (1.5 - 1.0) + 0.1);
  p.k_neutral = 0.5;  // half the neutral angle
  EXPECT_NEAR(touchdownAngle(1.5, 0.15, p), 0.5 * std::asin(0.25) + 0.125,
              kTol);
  p.k_neutral = 0.0;  // placement by K_f and θ_b only
  EXPECT_NEAR(touchdownAngle(1.5, 0.15, p), 0.125, kTol);
}

TEST(controller_fsm_controller, SwitchDebounceExtension) {
  FsmParams p = testParams();
  // Between 39 and 40 samples of 0.5 ms, so that rounding of t cannot move
  // the event by a sample: switch events are accepted from 40 samples on.
  p.switch_debounce_time = 0.01975;
  Driver d{p};
  d.steps(100);  // 50 ms of flight from the first sample: past the debounce
  d.reading.foot_switch = true;
  d.step();
  ASSERT_EQ(d.state.phase, Phase::kHold);
  const double t_td = d.now();
  // The toe bounces off for one sample 5 ms after touchdown: no lift-off.
  d.steps(9);
  d.reading.foot_switch = false;
  d.step();
  EXPECT_EQ(d.state.phase, Phase::kHold);
  EXPECT_EQ(d.state.last_event, Event::kTdPos);
  d.reading.foot_switch = true;
  d.steps(29);  // t − t_td = 19.5 ms
  d.reading.foot_switch = false;
  d.step();  // 20 ms ≥ 19.75 ms: lift_off allowed
  EXPECT_EQ(d.state.phase, Phase::kSwing);
  EXPECT_EQ(d.state.last_event, Event::kLiftOff);
  EXPECT_NEAR(d.state.stance_time, 0.02, kTol);
  EXPECT_NEAR(d.now() - t_td, 0.02, kTol);
  // The toe drags 10 ms after lift-off: no touchdown until 20 ms.
  d.steps(19);
  d.reading.foot_switch = true;
  d.step();
  EXPECT_EQ(d.state.phase, Phase::kSwing);
  d.steps(19);  // 19.5 ms
  EXPECT_EQ(d.state.phase, Phase::kSwing);
  d.step();  // 20 ms
  EXPECT_EQ(d.state.phase, Phase::kHold);
  EXPECT_EQ(d.state.last_event, Event::kTdPos);
}

TEST(controller_fsm_controller, NoDebounceByDefault) {
  Driver d{testParams()};  // switch_debounce_time = 0
  touchDownPositive(d);
  d.reading.foot_switch = false;
  d.step();  // one sample after touchdown
  EXPECT_EQ(d.state.phase, Phase::kSwing);
  d.reading.foot_switch = true;
  d.step();  // one sample after lift-off
  EXPECT_EQ(d.state.phase, Phase::kHold);
}

// A flight reading at t = 1.3 s, 0.3 s after lift-off: θ̄ = θ_f (t ≥ 1/(2 f_s))
// and r̄ = r_0 (t ≥ 1/f_r); returns the swing command for body pitch φ.
CurrentCommand swingAtTarget(const FsmParams& p, double phi) {
  FsmState state = initialState(p);
  state.started = true;
  state.t_previous = 1.29;
  state.t_lift_off = 1.0;
  state.theta_lift_off = -0.3;
  state.r_lift_off = 0.5;
  state.theta_touchdown = 0.2;
  SensorReading s = flightReading();
  s.t = 1.3;
  s.phi = phi;
  s.q1 = 0.1;
  s.q2 = -1.0;
  const CurrentCommand c = step(s, p, state);
  EXPECT_EQ(state.phase, Phase::kSwing);
  return c;
}

TEST(controller_fsm_controller, WorldFrameTouchdownAngle) {
  FsmParams p = testParams();
  p.k_1 = 0.01;  // small enough that nothing saturates
  p.k_2 = 0.01;
  p.touchdown_frame_world = 1.0;
  // θ_f = 0.2 in W, φ = 0.05: body-relative target θ̄ = 0.15, r̄ = 0.45.
  // IK by hand: q̄2 = −acos(((0.45/0.18)² − 5)/4) = −acos(0.3125),
  // q̄1 = −0.15 + atan2(sin q̄2, 2 + cos q̄2).
  const double q2_ref = -1.252972622867016;
  const double q1_ref = -0.5397607327974748;
  const CurrentCommand c = swingAtTarget(p, 0.05);
  EXPECT_NEAR(c.i1, -0.01 * (0.1 - q1_ref), kTol);   // eq. (21)
  EXPECT_NEAR(c.i2, -0.01 * (-1.0 - q2_ref), kTol);  // eq. (22)
}

TEST(controller_fsm_controller, BodyFrameTouchdownAngleIsTheDefault) {
  FsmParams p = testParams();
  p.k_1 = 0.01;  // small enough that nothing saturates
  p.k_2 = 0.01;
  // Default: θ̄ = θ_f = 0.2 relative to the body, whatever φ.
  const double q2_ref = -1.252972622867016;
  const double q1_ref = -0.5897607327974748;
  for (double phi : {0.0, 0.05, -0.2}) {
    const CurrentCommand c = swingAtTarget(p, phi);
    EXPECT_NEAR(c.i1, -0.01 * (0.1 - q1_ref), kTol) << phi;
    EXPECT_NEAR(c.i2, -0.01 * (-1.0 - q2_ref), kTol) << phi;
  }
  // World frame at φ = 0 is the same command.
  p.touchdown_frame_world = 1.0;
  const CurrentCommand c = swingAtTarget(p, 0.0);
  EXPECT_NEAR(c.i1, -0.01 * (0.1 - q1_ref), kTol);
}

TEST(controller_fsm_controller, ExtensionsDeterministicAndAllocationFree) {
  const FsmParams p = extensionParams();
  StrideGenerator gen(1e-4);
  std::vector<SensorReading> input;
  for (long k = 0; k < 8000; ++k) input.push_back(gen.sample(k));
  std::vector<CurrentCommand> out_a(input.size()), out_b(input.size());
  FsmState a = initialState(p), b = initialState(p);
  const long before = g_allocations.load();
  for (std::size_t k = 0; k < input.size(); ++k) out_a[k] = step(input[k], p, a);
  EXPECT_EQ(g_allocations.load() - before, 0);
  for (std::size_t k = 0; k < input.size(); ++k) out_b[k] = step(input[k], p, b);
  for (std::size_t k = 0; k < input.size(); ++k) {
    ASSERT_TRUE(sameBits(out_a[k].i1, out_b[k].i1) &&
                sameBits(out_a[k].i2, out_b[k].i2))
        << "k=" << k;
  }
  EXPECT_TRUE(sameState(a, b));
}

}  // namespace
}  // namespace hoptune::controller
