// validateForHardware(): the baseline passes; each hardware limit refuses a
// set beyond it with a message naming the field, its value and the limit.
#include "robot/hardware_limits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "common/exact_number.h"
#include "hardware_test_data.h"

namespace hoptune::robot {
namespace {

using test::baselineParams;
using test::kenkenLimits;

std::string refusal(const controller::FsmParams& p, const HardwareLimits& l = kenkenLimits()) {
  try {
    validateForHardware(p, l, "set.yaml");
  } catch (const controller::ParamError& e) {
    return e.what();
  }
  return "";
}

void expectContains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

TEST(robot_hardware_limits, BaselineAndDefaultsPass) {
  EXPECT_EQ(refusal(baselineParams()), "");
  // The defaults of FsmParams are a first guess, but also hardware-safe.
  EXPECT_EQ(refusal(controller::FsmParams{}), "");
}

TEST(robot_hardware_limits, LimitsFromTheModelAreRequired) {
  controller::FsmParams p = baselineParams();
  const std::string e = refusal(p, HardwareLimits{});
  expectContains(e, "current_max");
  expectContains(e, "not a finite number");
}

TEST(robot_hardware_limits, CurrentLimits) {
  HardwareLimits l = kenkenLimits();
  l.current_max = 0.008;  // a smaller valve
  std::string e = refusal(baselineParams(), l);
  expectContains(e, "field 'i1_max': value 0.01");
  expectContains(e, "(0, 0.008] A");
  controller::FsmParams p = baselineParams();
  p.i2_max = 0.0;
  expectContains(refusal(p), "field 'i2_max': value 0");
  p = baselineParams();
  p.i2_max = 0.005;
  p.i_c = 0.006;
  expectContains(refusal(p), "field 'i_c': value 0.006");
}

TEST(robot_hardware_limits, LegLengthAndLegAngleRanges) {
  controller::FsmParams p = baselineParams();
  p.r_max = 0.53;  // within the FSM's [l, 3 l] but beyond the knee stop
  std::string e = refusal(p);
  expectContains(e, "field 'r_max': value 0.53");
  expectContains(e, "leg_length_min, leg_length_max");
  p = baselineParams();
  p.r_ret = 0.30;
  expectContains(refusal(p), "field 'r_ret'");
  p = baselineParams();
  p.theta_b = 0.45;  // within the FSM's ±0.5 rad
  expectContains(refusal(p),
                 "field 'theta_b': value 0.45 is outside the hardware range [-0.4, 0.4]");
}

TEST(robot_hardware_limits, LegAngleRangeMustBeReachableWithinTheJointStops) {
  HardwareLimits l = kenkenLimits();
  l.leg_angle_max = 1.0;  // θ = 1 rad at r = 0.31 m needs q1 = −1.52 < hip_min
  const std::string e = refusal(baselineParams(), l);
  expectContains(e, "is not reachable within the hip stops");
}

TEST(robot_hardware_limits, GainBounds) {
  const struct {
    const char* key;
    double controller::FsmParams::*member;
    double value;
    const char* limit;
  } cases[] = {
      {"k_p", &controller::FsmParams::k_p, 0.6, "position_gain_max"},
      {"k_1", &controller::FsmParams::k_1, 0.9, "position_gain_max"},
      {"k_2", &controller::FsmParams::k_2, 0.51, "position_gain_max"},
      {"k_d", &controller::FsmParams::k_d, 0.01, "rate_gain_max"},
      {"k_f", &controller::FsmParams::k_f, 0.8, "speed_gain_max"},
  };
  for (const auto& c : cases) {
    controller::FsmParams p = baselineParams();
    p.*(c.member) = c.value;
    ASSERT_NO_THROW(validate(p));  // inside the FSM's own ranges
    const std::string e = refusal(p);
    expectContains(e, std::string("field '") + c.key + "'");
    expectContains(e, c.limit);
  }
}

TEST(robot_hardware_limits, RateEstimatorOfTheTwoKilohertzLoop) {
  controller::FsmParams p = baselineParams();
  p.sample_period = 0.001;  // a 1 kHz estimator on the 2 kHz loop
  p.rate_cutoff_frequency = 50.0;
  std::string e = refusal(p);
  expectContains(e, "field 'sample_period': value 0.001");
  expectContains(e, "must equal loop_period");
  p = baselineParams();
  p.rate_cutoff_frequency = 400.0;
  expectContains(refusal(p), "field 'rate_cutoff_frequency': value 400");
  p.rate_cutoff_frequency = 2.0;
  expectContains(refusal(p), "field 'rate_cutoff_frequency': value 2");
}

TEST(robot_hardware_limits, FallDetectionCannotBeSwitchedOff) {
  controller::FsmParams p = baselineParams();
  p.fall_z_min = 0.0;
  expectContains(refusal(p), "field 'fall_z_min': value 0");
  p = baselineParams();
  p.fall_phi_max = 1.5;
  expectContains(refusal(p), "field 'fall_phi_max': value 1.5");
}

TEST(robot_hardware_limits, InconsistentLimitsAreRefused) {
  HardwareLimits l = kenkenLimits();
  l.z_min = 2.0;
  expectContains(refusal(baselineParams(), l), "hardware limit 'z_min'");
  l = kenkenLimits();
  l.rate_cutoff_max = 1500.0;
  expectContains(refusal(baselineParams(), l), "Nyquist");
  l = kenkenLimits();
  l.joint_rate_max = -1.0;
  expectContains(refusal(baselineParams(), l), "'joint_rate_max'");
}

TEST(robot_hardware_limits, EveryRecordIsSound) {
  // The limits from the model are NaN until `hoptune export` fills them in,
  // so the defaults are checked filled in with Kenken's.
  EXPECT_EQ(common::fieldTableProblems(kHardwareLimitFields, kenkenLimits(), common::formatExact),
            std::vector<std::string>{});
  // Those are the only defaults without a value.
  const HardwareLimits defaults;
  int from_model = 0;
  for (const HardwareLimitField& f : kHardwareLimitFields)
    from_model += std::isnan(defaults.*(f.member));
  EXPECT_EQ(from_model, 9);
}

TEST(robot_hardware_limits, ValidateLimitsRefusesJustOutsideEveryFiniteEnd) {
  // At an open end the end itself, at a closed end one ulp beyond it; an
  // unbounded end only refuses the infinities, which the finite check names.
  int refused = 0;
  for (const HardwareLimitField& f : kHardwareLimitFields) {
    for (const double value : common::nearestOutside(f)) {
      if (std::isinf(value)) continue;
      ++refused;
      HardwareLimits l = kenkenLimits();
      l.*(f.member) = value;
      EXPECT_EQ(refusal(baselineParams(), l),
                "set.yaml: hardware limit '" + std::string(f.key) + "': value " +
                    common::formatExact(value) + " is outside " +
                    common::rangeText(f, common::formatExact));
    }
  }
  EXPECT_EQ(refused, 16);  // current_max at both ends, the lower end of 14 more
}

TEST(robot_hardware_limits, ReferenceShowsTheLimitsFromTheModelWithoutDefault) {
  const std::vector<common::ReferenceRow> rows = hardwareLimitsReference();
  ASSERT_EQ(rows.size(), kHardwareLimitFields.size());
  EXPECT_EQ(rows[0].key, "current_max");
  EXPECT_EQ(rows[0].range, "(0, 1]");
  EXPECT_EQ(rows[0].default_value, "–");
  EXPECT_EQ(rows[14].key, "loop_period");
  EXPECT_EQ(rows[14].range, "(0, inf)");
  EXPECT_EQ(rows[14].default_value, "0.0005");
}

TEST(robot_hardware_limits, FsmRangesAreCheckedFirst) {
  controller::FsmParams p = baselineParams();
  p.k_1 = std::nan("");
  expectContains(refusal(p), "key 'k_1' = nan");
}

}  // namespace
}  // namespace hoptune::robot
