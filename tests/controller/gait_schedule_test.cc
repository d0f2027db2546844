// The gait schedule's pure parts: interpolation of a library's sets (exact at
// the tuned speeds, linear between them), the nearest set, the library's
// validation, and apex detection from the controller's own state.
#include "controller/gait_schedule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

namespace hoptune::controller {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

// Three sets at 0, 1 and 2.5 m/s whose tuned gains differ (each inside its
// valid range), the rest the defaults.
GaitLibrary threeSets() {
  GaitLibrary lib;
  lib.speeds = {0.0, 1.0, 2.5};
  lib.names = {"v_0.00", "v_1.00", "v_2.50"};
  const double k_p[] = {0.002, 0.004, 0.003};
  const double phi_d[] = {-0.15, -0.05, 0.01};
  const double theta_b[] = {0.2, 0.25, 0.3};
  const double k_neutral[] = {0.6, 0.3, 0.35};
  for (int i = 0; i < 3; ++i) {
    FsmParams p;
    p.k_p = k_p[i];
    p.phi_d = phi_d[i];
    p.theta_b = theta_b[i];
    p.k_neutral = k_neutral[i];
    p.xdot_d = lib.speeds[i];
    lib.sets.push_back(p);
  }
  return lib;
}

TEST(gait_schedule, InterpolationIsExactAtTunedSpeedsAndLinearBetween) {
  const GaitLibrary lib = threeSets();
  validateGaitLibrary(lib, "test");
  for (size_t i = 0; i < lib.speeds.size(); ++i) {
    const ActiveSet a = gaitSetFor(lib, lib.speeds[i], GaitBlend::kInterpolate);
    for (const FsmParamField& f : kFsmParamFields)
      EXPECT_EQ(a.params.*(f.member), lib.sets[i].*(f.member)) << f.key << " at " << lib.speeds[i];
    EXPECT_EQ(activeSetLabel(lib, a), lib.names[i]);
  }
  // 1.75 m/s is half-way between 1.0 and 2.5: every field the mean of the two.
  const ActiveSet mid = gaitSetFor(lib, 1.75, GaitBlend::kInterpolate);
  EXPECT_EQ(mid.lower, 1);
  EXPECT_EQ(mid.upper, 2);
  EXPECT_DOUBLE_EQ(mid.weight, 0.5);
  EXPECT_DOUBLE_EQ(mid.params.k_p, 0.0035);
  EXPECT_DOUBLE_EQ(mid.params.phi_d, -0.02);
  EXPECT_DOUBLE_EQ(mid.params.theta_b, 0.275);
  EXPECT_DOUBLE_EQ(mid.params.k_neutral, 0.325);
  EXPECT_EQ(mid.params.xdot_d, 1.75);
  EXPECT_EQ(activeSetLabel(lib, mid), "v_1.00..v_2.50 (w = 0.500)");
  // Linear: at 0.3 m/s, 30 % of the way from the 0 m/s set to the 1 m/s set.
  const ActiveSet a = gaitSetFor(lib, 0.3, GaitBlend::kInterpolate);
  EXPECT_NEAR(a.params.k_p, 0.7 * 0.002 + 0.3 * 0.004, 1e-17);
  EXPECT_NEAR(a.params.phi_d, 0.7 * -0.15 + 0.3 * -0.05, 1e-16);
  EXPECT_NEAR(a.params.k_neutral, 0.7 * 0.6 + 0.3 * 0.3, 1e-16);
  EXPECT_EQ(a.params.xdot_d, 0.3);
  // Every interpolated set is valid (the argument of gait_schedule.h).
  for (double v = 0; v <= 2.5; v += 0.01)
    EXPECT_NO_THROW(validate(gaitSetFor(lib, v, GaitBlend::kInterpolate).params, "blend")) << v;
}

TEST(gait_schedule, NearestTakesTheClosestTunedSetWithTheProfilesSpeed) {
  const GaitLibrary lib = threeSets();
  const ActiveSet a = gaitSetFor(lib, 0.4, GaitBlend::kNearest);
  EXPECT_EQ(a.lower, 0);
  EXPECT_EQ(a.params.k_p, lib.sets[0].k_p);
  EXPECT_EQ(a.params.xdot_d, 0.4);
  EXPECT_EQ(gaitSetFor(lib, 0.6, GaitBlend::kNearest).lower, 1);
  EXPECT_EQ(gaitSetFor(lib, 0.5, GaitBlend::kNearest).lower, 0) << "the midpoint takes the lower";
  EXPECT_EQ(gaitSetFor(lib, 2.0, GaitBlend::kNearest).lower, 2);
  EXPECT_NE(errorOf([&] { gaitSetFor(lib, 2.6, GaitBlend::kNearest); })
                .find("desired speed 2.6 m/s is outside its range [0, 2.5] m/s"),
            std::string::npos);
}

TEST(gait_schedule, ValidationRefusesWhatCannotBeBlended) {
  GaitLibrary lib = threeSets();
  lib.sets[1].hold_attitude = 1.0;
  EXPECT_NE(errorOf([&] { validateGaitLibrary(lib, "lib"); })
                .find("lib (v_1.00): key 'hold_attitude' = 1 differs from v_0.00's 0"),
            std::string::npos);
  lib = threeSets();
  lib.sets[2].sample_period = 0.001;
  EXPECT_NE(errorOf([&] { validateGaitLibrary(lib, "lib"); }).find("key 'sample_period'"),
            std::string::npos);
  lib = threeSets();
  lib.speeds[2] = 1.0;
  EXPECT_NE(errorOf([&] { validateGaitLibrary(lib, "lib"); })
                .find("speed 1 m/s does not increase"),
            std::string::npos);
  lib = threeSets();
  lib.sets[0].k_p = 2.0;  // outside [0, 1]
  EXPECT_NE(errorOf([&] { validateGaitLibrary(lib, "lib"); }).find("k_p"), std::string::npos);
  EXPECT_NE(errorOf([] { validateGaitLibrary(GaitLibrary{}, "lib"); }).find("no tuned set"),
            std::string::npos);
  // The profile is read against the library's range.
  EXPECT_NE(errorOf([] {
              profileForLibrary(threeSets(), "0:0,5:3", "--speed-profile", ProfileShape::kRamp);
            }).find("--speed-profile: entry 2 '5:3': speed 3 m/s is outside the valid range "
                    "[0, 2.5] m/s"),
            std::string::npos);
}

TEST(gait_schedule, ApexIsTheFirstFlightSampleWithZdotNotPositiveAfterARise) {
  FsmState fsm;
  GaitScheduleState s;
  auto sample = [&](Phase phase, double zdot) {
    fsm.phase = phase;
    fsm.estimator.rate.z = zdot;
    return passedApex(fsm, s);
  };
  // A drop: falling from the start, no apex before the first touchdown.
  EXPECT_FALSE(sample(Phase::kSwing, 0.0));
  EXPECT_FALSE(sample(Phase::kSwing, -0.5));
  // Stance: ż changes sign at the bottom, which is no apex.
  EXPECT_FALSE(sample(Phase::kPitch, -0.2));
  EXPECT_FALSE(sample(Phase::kExtend, 0.4));
  EXPECT_FALSE(sample(Phase::kPose, 0.8));
  // Flight: rising, then the apex once, then falling.
  EXPECT_FALSE(sample(Phase::kSwing, 0.9));
  EXPECT_FALSE(sample(Phase::kSwing, 0.01));
  EXPECT_TRUE(sample(Phase::kSwing, -0.001));
  EXPECT_FALSE(sample(Phase::kSwing, -0.3));
  EXPECT_FALSE(sample(Phase::kSwing, -0.9));
  // A stance entered while still rising (a short hop) does not carry the rise.
  EXPECT_FALSE(sample(Phase::kSwing, 0.2));
  EXPECT_FALSE(sample(Phase::kHold, -0.1));
  EXPECT_FALSE(sample(Phase::kSwing, -0.1));
}

}  // namespace
}  // namespace hoptune::controller
