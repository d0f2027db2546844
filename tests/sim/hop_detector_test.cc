#include "sim/hop_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "test_util.h"

namespace hoptune::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.80665;
constexpr double kDt = 0.001;  // the default output interval

/// A synthetic hopper sampled every millisecond: stance from 0.1 s to 0.3 s
/// (hip height 0.45 − 0.05 sin(π(t − 0.1)/0.2), bottom at 0.2 s), then a
/// ballistic flight that returns to 0.45 m at 0.6 s (apex at 0.45 s), then
/// stance again. Forward speed 0.8 m/s, supply energy 10 J/s.
Sample hopper(int k) {
  Sample s;
  s.t = k * kDt;
  const double t = s.t;
  s.q.x = 0.8 * t;
  s.hip_supply_energy = 6.0 * t;
  s.knee_supply_energy = 4.0 * t;
  s.q.phi = 0.1 * std::sin(4 * kPi * (t - 0.1));  // extremes at 0.225 s and 0.475 s
  if (t < 0.1 - 1e-9) {  // falling onto the ground at g·0.15 m/s
    const double tau = t - 0.1;
    s.q.z = 0.45 - kG * 0.15 * tau - 0.5 * kG * tau * tau;
    s.foot_switch = false;
  } else if (t < 0.3 - 1e-9) {
    s.q.z = 0.45 - 0.05 * std::sin(kPi * (t - 0.1) / 0.2);
    s.foot_switch = true;
  } else if (t < 0.6 - 1e-9) {
    const double tau = t - 0.3;
    s.q.z = 0.45 + kG * 0.15 * tau - 0.5 * kG * tau * tau;
    s.foot_switch = false;
  } else {
    s.q.z = 0.45 - 0.05 * std::sin(kPi * (t - 0.6) / 0.2);
    s.foot_switch = true;
  }
  return s;
}

std::vector<HopRecord> detect(const std::function<Sample(int)>& gen, int n) {
  HopDetector d;
  for (int k = 0; k <= n; ++k) d.add(gen(k));
  return d.hops();
}

TEST(HopDetectorTest, FindsTheEventsOfASyntheticHop) {
  const std::vector<HopRecord> hops = detect(hopper, 700);
  ASSERT_EQ(hops.size(), 1u);
  const HopRecord& h = hops[0];
  // Events are resolved to the 1 ms output interval; the samples fall on
  // the event times, so they come out exact up to the float grid (1e-9 s).
  EXPECT_NEAR(h.touchdown, 0.1, 1e-9);
  EXPECT_NEAR(h.bottom, 0.2, 1e-9);
  EXPECT_NEAR(h.lift_off, 0.3, 1e-9);
  EXPECT_NEAR(h.apex, 0.45, 1e-9);
  EXPECT_NEAR(h.next_touchdown, 0.6, 1e-9);
  EXPECT_NEAR(h.period(), 0.5, 1e-9);
  EXPECT_NEAR(h.stance_time(), 0.2, 1e-9);
  // Apex of the parabola: 0.45 + (g·0.15)²/(2g).
  EXPECT_NEAR(h.apex_height, 0.45 + kG * 0.15 * 0.15 / 2, 1e-12);
  EXPECT_NEAR(h.bottom_height, 0.40, 1e-12);
  EXPECT_NEAR(h.forward_speed, 0.8, 1e-9);
  EXPECT_NEAR(h.supply_energy, 10.0 * 0.5, 1e-9);
  EXPECT_NEAR(h.pitch_max, 0.1, 1e-12);  // both extremes fall on the sample grid
  EXPECT_NEAR(h.pitch_min, -0.1, 1e-12);
}

TEST(HopDetectorTest, ToeBouncesDoNotSplitAStance) {
  // The toe's impact bounces open the switch for a millisecond or two after
  // touchdown; a bounce is not a hop.
  auto bouncing = [](int k) {
    Sample s = hopper(k);
    if (k == 115 || k == 116 || k == 130 || k == 615) s.foot_switch = false;
    return s;
  };
  const std::vector<HopRecord> hops = detect(bouncing, 700);
  ASSERT_EQ(hops.size(), 1u);
  EXPECT_NEAR(hops[0].touchdown, 0.1, 1e-9);
  EXPECT_NEAR(hops[0].bottom, 0.2, 1e-9);
  EXPECT_NEAR(hops[0].lift_off, 0.3, 1e-9);
  EXPECT_NEAR(hops[0].next_touchdown, 0.6, 1e-9);
}

TEST(HopDetectorTest, EventsStayInsideTheirPhase) {
  // Paper Fig. 5 orders the events touchdown ≤ bottom ≤ lift-off ≤ apex ≤
  // next touchdown: the bottom is the lowest hip height in stance and the
  // apex the highest in the flight that follows. Two physically consistent
  // hops where the hip height is still moving the same way across a contact
  // change must keep that order.
  // (a) Tipping over: the hip sinks at 0.25 m/s through the stance and keeps
  // sinking after the toe leaves the ground at 0.3 s, until the toe lands
  // again at 0.4 s. The lowest hip height in stance is at lift-off, and the
  // highest in flight is at lift-off too.
  auto tipping = [](int k) {
    Sample s;
    s.t = k * kDt;
    const double t = s.t;
    s.foot_switch = (t >= 0.1 - 1e-9 && t < 0.3 - 1e-9) || t >= 0.4 - 1e-9;
    if (t < 0.3 - 1e-9) {
      s.q.z = 0.45 - 0.25 * (t - 0.1);
    } else {
      const double tau = t - 0.3;
      s.q.z = 0.40 - 0.25 * tau - 0.5 * kG * tau * tau;
    }
    return s;
  };
  std::vector<HopRecord> hops = detect(tipping, 500);
  ASSERT_EQ(hops.size(), 1u);
  EXPECT_LE(hops[0].touchdown, hops[0].bottom);
  EXPECT_LE(hops[0].bottom, hops[0].lift_off);
  EXPECT_LE(hops[0].lift_off, hops[0].apex);
  EXPECT_LE(hops[0].apex, hops[0].next_touchdown);
  // (b) An early touchdown: the hopper's toe lands at 0.42 s, before the
  // flight apex of 0.45 s, while the hip is still rising.
  auto early = [](int k) {
    Sample s = hopper(k);
    if (s.t >= 0.42 - 1e-9) s.foot_switch = true;
    return s;
  };
  hops = detect(early, 600);
  ASSERT_GE(hops.size(), 1u);
  EXPECT_NEAR(hops[0].next_touchdown, 0.42, 1e-9);
  EXPECT_LE(hops[0].lift_off, hops[0].apex);
  EXPECT_LE(hops[0].apex, hops[0].next_touchdown);
}

}  // namespace
}  // namespace hoptune::sim
