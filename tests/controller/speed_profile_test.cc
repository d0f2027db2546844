// The desired-speed profile: strict parsing, and its value over time against
// the closed-form ramp and step.
#include "controller/speed_profile.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>

namespace hoptune::controller {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ProfileError& e) {
    return e.what();
  }
  return "(no ProfileError)";
}

SpeedProfile parse(const std::string& text, ProfileShape shape = ProfileShape::kRamp) {
  return parseSpeedProfile(text, "--speed-profile", 0.0, 2.5, shape);
}

TEST(speed_profile, ParsesBreakpointsExactly) {
  const SpeedProfile p = parse("0:0,4:1.0, 8 : 2.0 ,12:0.5");
  ASSERT_EQ(p.points.size(), 4u);
  EXPECT_EQ(p.points[1].time, 4.0);
  EXPECT_EQ(p.points[1].speed, 1.0);
  EXPECT_EQ(p.points[2].time, 8.0);
  EXPECT_EQ(p.points[3].speed, 0.5);
  // A single breakpoint is a constant profile.
  EXPECT_EQ(parse("0:1.25").at(17.0), 1.25);
  // toString reads back to the same breakpoints.
  const SpeedProfile q = parse(toString(p));
  ASSERT_EQ(q.points.size(), p.points.size());
  for (size_t i = 0; i < p.points.size(); ++i) {
    EXPECT_EQ(q.points[i].time, p.points[i].time);
    EXPECT_EQ(q.points[i].speed, p.points[i].speed);
  }
}

TEST(speed_profile, RefusesBadEntriesNamingFlagEntryValueAndRange) {
  struct Case {
    std::string text, expected;
  };
  const Case cases[] = {
      {"", "--speed-profile: empty"},
      {"1:0,4:1", "--speed-profile: entry 1 '1:0': the first time is 1 s; it must be 0"},
      {"0:0,4:1,4:2", "entry 3 '4:2': time 4 s does not increase (the previous is 4 s)"},
      {"0:0,4:1,3:2", "entry 3 '3:2': time 3 s does not increase"},
      {"0:0,4:3", "entry 2 '4:3': speed 3 m/s is outside the valid range [0, 2.5] m/s"},
      {"0:-0.5", "entry 1 '0:-0.5': speed -0.5 m/s is outside the valid range [0, 2.5] m/s"},
      {"0:0,4", "entry 2 '4' is not time:speed"},
      {"0:0,4:1:2", "entry 2 '4:1:2' is not time:speed"},
      {"0:0,,4:1", "entry 2 '' is not time:speed"},
      {"0:0,4:1,", "entry 3 '' is not time:speed"},
      {"0:0,x:1", "entry 2 'x:1': time 'x' is not a finite decimal number"},
      {"0:0,4:0x1", "entry 2 '4:0x1': speed '0x1' is not a finite decimal number"},
      {"0:0,inf:1", "time 'inf' is not a finite decimal number"},
      {"0:nan", "speed 'nan' is not a finite decimal number"},
      {"0:0,4000:1", "entry 2 '4000:1': time 4000 s is outside the valid range [0, 3600] s"},
  };
  for (const Case& c : cases) {
    const std::string e = errorOf([&] { parse(c.text); });
    EXPECT_NE(e.find(c.expected), std::string::npos) << "'" << c.text << "': " << e;
    EXPECT_EQ(e.rfind("--speed-profile", 0), 0u) << e;
  }
  EXPECT_NE(errorOf([] { profileShapeFromString("smooth", "--profile-shape"); })
                .find("--profile-shape: 'smooth' is not a profile shape (ramp or step)"),
            std::string::npos);
}

TEST(speed_profile, RampIsLinearBetweenBreakpointsAndHoldsOutside) {
  const SpeedProfile p = parse("0:0,4:1.0,8:2.0,12:0.5");
  EXPECT_EQ(p.at(-1.0), 0.0);
  EXPECT_EQ(p.at(0.0), 0.0);
  // v(t) = 0.25 t on [0, 4], 1 + 0.25 (t − 4) on [4, 8], 2 − 0.375 (t − 8) on [8, 12].
  for (double t : {0.5, 1.0, 2.0, 3.9}) EXPECT_NEAR(p.at(t), 0.25 * t, 1e-15) << t;
  for (double t : {4.0, 5.0, 6.5, 7.99}) EXPECT_NEAR(p.at(t), 1.0 + 0.25 * (t - 4), 1e-15) << t;
  for (double t : {8.0, 9.0, 11.0}) EXPECT_NEAR(p.at(t), 2.0 - 0.375 * (t - 8), 1e-15) << t;
  EXPECT_EQ(p.at(12.0), 0.5);
  EXPECT_EQ(p.at(30.0), 0.5);
  EXPECT_EQ(p.segment(-1.0), 0);
  EXPECT_EQ(p.segment(3.99), 0);
  EXPECT_EQ(p.segment(4.0), 1);
  EXPECT_EQ(p.segment(11.9), 2);
  EXPECT_EQ(p.segment(12.0), 3);
  EXPECT_EQ(p.segment(100.0), 3);
}

TEST(speed_profile, StepHoldsEachBreakpointUntilTheNext) {
  const SpeedProfile p = parse("0:0,4:1.0,8:2.0,12:0.5", ProfileShape::kStep);
  EXPECT_EQ(p.at(0.0), 0.0);
  EXPECT_EQ(p.at(3.999), 0.0);
  EXPECT_EQ(p.at(4.0), 1.0);
  EXPECT_EQ(p.at(7.5), 1.0);
  EXPECT_EQ(p.at(8.0), 2.0);
  EXPECT_EQ(p.at(11.99), 2.0);
  EXPECT_EQ(p.at(12.0), 0.5);
  EXPECT_EQ(p.at(99.0), 0.5);
}

}  // namespace
}  // namespace hoptune::controller
