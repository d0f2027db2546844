// The robot limits file (robot_limits.h): it round-trips, the committed
// Kenken file reads, every rule of the reader refuses with file, key, value
// and range; a hardware file's own section may be stricter but never
// weaker, per side; and the loop run with the robot's limits sends the
// frames of issue #18 finding 4 (z = 0.01 m, z = 100 m, x = 1e6 m) to the
// safe state, which a loosened, resealed file alone answered with OK.
#include "robot/robot_limits.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "hardware_test_data.h"
#include "robot/robot_loop.h"

namespace hoptune::robot {
namespace {

using test::baselineHardware;
using test::kenkenLimits;
using test::loosenedHardware;

constexpr double kPeriod = 0.0005;

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string goodText() { return robotLimitsToText(kenkenLimits(), "tests"); }

// The refusal of `text`, or "" when it reads.
std::string refusal(const std::string& text) {
  try {
    robotLimitsFromText(text, "limits.yaml");
  } catch (const RobotLimitsError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void expectContains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

TEST(robot_robot_limits, RoundTripsBitForBit) {
  const HardwareLimits back = robotLimitsFromText(goodText(), "limits.yaml");
  for (const HardwareLimitField& field : kHardwareLimitFields) {
    EXPECT_TRUE(sameBits(back.*(field.member), kenkenLimits().*(field.member))) << field.key;
  }
  expectContains(goodText(), "format: hoptune-robot-limits-1\nrobot_model: kenken\nlimits:\n");
}

TEST(robot_robot_limits, TheCommittedKenkenFileHoldsKenkensLimits) {
  const HardwareLimits committed = readRobotLimits(test::robotLimitsFile());
  for (const HardwareLimitField& field : kHardwareLimitFields) {
    EXPECT_TRUE(sameBits(committed.*(field.member), kenkenLimits().*(field.member))) << field.key;
  }
}

TEST(robot_robot_limits, EveryRuleOfTheReaderRefuses) {
  const std::string good = goodText();
  ASSERT_EQ(refusal(good), "");
  const struct {
    const char* name;
    std::string text;
    const char* expected;
  } cases[] = {
      {"missing key", replaced(good, "  z_max: 1.5  # m\n", ""),
       "limits.yaml: key 'limits.z_max' is missing (valid range (-inf, inf) m)"},
      {"unknown key", replaced(good, "  z_max: 1.5", "  z_maximum: 2\n  z_max: 1.5"),
       "key 'limits.z_maximum' is unknown"},
      {"unknown top-level key", good + "comment: 1\n", "key 'comment' is unknown"},
      {"duplicate key", replaced(good, "  z_max: 1.5", "  z_max: 1.4\n  z_max: 1.5"),
       "key 'limits.z_max' is given twice"},
      {"out of range", replaced(good, "current_max: 0.01", "current_max: 2"),
       "key 'limits.current_max' = 2 is outside the valid range (0, 1] A"},
      {"open end", replaced(good, "joint_rate_max: 200", "joint_rate_max: 0"),
       "key 'limits.joint_rate_max' = 0 is outside the valid range (0, inf) rad/s"},
      {"not a number", replaced(good, "z_max: 1.5", "z_max: '1.5'"),
       "key 'limits.z_max' = '1.5' is not a finite number"},
      {"infinite", replaced(good, "x_abs_max: 1000", "x_abs_max: .inf"),
       "key 'limits.x_abs_max' = '.inf' is not a finite number"},
      {"robot model", replaced(good, "robot_model: kenken", "robot_model: other"),
       "key 'robot_model' = 'other', expected 'kenken'"},
      {"format", replaced(good, "format: hoptune-robot-limits-1", "format: hoptune-robot-limits-2"),
       "key 'format' = 'hoptune-robot-limits-2', expected 'hoptune-robot-limits-1'"},
      {"no format", replaced(good, "format: hoptune-robot-limits-1\n", ""),
       "key 'format' is missing"},
      {"no limits", good.substr(0, good.find("limits:\n")), "key 'limits' is missing"},
      {"min above max", replaced(good, "z_min: -0.05", "z_min: 2"),
       "hardware limit 'z_min': value 2 is not below z_max = 1.5"},
      {"two documents", good + "---\nformat: x\n", "holds 2 YAML documents"},
  };
  for (const auto& c : cases) {
    const std::string e = refusal(c.text);
    expectContains(e, c.expected);
    EXPECT_EQ(e.rfind("limits.yaml: ", 0), 0u) << c.name << ": " << e;
  }
  try {
    readRobotLimits(test::sourceDir() + "/config/absent_robot_limits.yaml");
    ADD_FAILURE() << "an absent file was read";
  } catch (const RobotLimitsError& e) {
    expectContains(e.what(), "absent_robot_limits.yaml: cannot open the file");
  }
}

// The refusal of a hardware file section `file` on a robot with Kenken's limits.
std::string weakerRefusal(const HardwareLimits& file) {
  try {
    stricterLimits(file, "hw.yaml", kenkenLimits(), "robot.yaml");
  } catch (const controller::ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(robot_robot_limits, AStricterFileLimitIsKeptAndAWeakerOneRefusedOnEachSide) {
  const HardwareLimits robot = kenkenLimits();
  HardwareLimits file = robot;
  file.x_abs_max = 10.0;         // upper bound, lower
  file.fall_z_min_floor = 0.2;   // lower bound, higher
  file.knee_min = -2.0;          // a model stop, inside
  file.joint_margin = 0.1;       // upper bound, lower
  EXPECT_EQ(weakerRefusal(file), "");
  const HardwareLimits stricter = stricterLimits(file, "hw.yaml", robot, "robot.yaml");
  EXPECT_EQ(stricter.x_abs_max, 10.0);
  EXPECT_EQ(stricter.fall_z_min_floor, 0.2);
  EXPECT_EQ(stricter.knee_min, -2.0);
  EXPECT_EQ(stricter.joint_margin, 0.1);
  EXPECT_EQ(stricter.z_max, robot.z_max);

  file = robot;
  file.x_abs_max = 1000.5;
  expectContains(weakerRefusal(file),
                 "hw.yaml: hardware limit 'x_abs_max': value 1000.5 m is weaker than the robot's "
                 "1000 m (robot.yaml; an upper bound, it may only be lower)");
  file = robot;
  file.fall_z_min_floor = 0.1;
  expectContains(weakerRefusal(file),
                 "hardware limit 'fall_z_min_floor': value 0.1 m is weaker than the robot's 0.15 "
                 "m (robot.yaml; a lower bound, it may only be higher)");
  file = robot;
  file.hip_min = robot.hip_min - 0.01;  // a stop outside the robot's
  expectContains(weakerRefusal(file), "hardware limit 'hip_min'");
  file = robot;
  file.loop_period = 0.00025;  // even a faster loop is not this robot's
  expectContains(weakerRefusal(file),
                 "hardware limit 'loop_period': value 0.00025 s is weaker than the robot's "
                 "0.0005 s (robot.yaml; a property of the robot, it must be equal)");
}

TEST(robot_robot_limits, TheLoosenedResealedSetOfTheFindingIsRefused) {
  const HardwareParams loose = loosenedHardware();
  // On its own it passes, sealed: the checksum cannot tell.
  const HardwareParams read = hardwareParamsFromText(hardwareParamsToText(loose), "hw.yaml");
  EXPECT_EQ(read.params.k_p, 1.0);
  try {
    limitsOnRobot(read, "hw.yaml", kenkenLimits(), "robot.yaml");
    ADD_FAILURE() << "the loosened set was accepted";
  } catch (const controller::ParamError& e) {
    expectContains(e.what(), "hw.yaml with the robot limits of robot.yaml: field 'k_p': value 1");
  }
  // The parameters alone within the robot's limits, the section loosened.
  HardwareParams section_only = baselineHardware();
  section_only.limits = loose.limits;
  try {
    limitsOnRobot(section_only, "hw.yaml", kenkenLimits(), "robot.yaml");
    ADD_FAILURE() << "the loosened section was accepted";
  } catch (const controller::ParamError& e) {
    expectContains(e.what(), "hw.yaml: hardware limit 'position_gain_max': value 1 A/rad is "
                             "weaker than the robot's 0.5 A/rad");
  }
}

// What the loop answered to frames spoilt by `spoil`, sent after 200 valid
// ones, until SAFE or for 60 frames.
struct Outcome {
  bool any_ok = false;
  double safe_after = -1.0;  ///< Time from the last valid frame to SAFE [s].
};

Outcome feed(const LoopConfig& config, void (*spoil)(SensorFrame&)) {
  const std::vector<SensorFrame> stream = test::hoppingStream(400);
  LoopState state = initialLoopState(config);
  LoopEvents events;
  for (int k = 0; k < 200; ++k) {
    events.size = 0;
    EXPECT_EQ(handleFrame(stream[static_cast<std::size_t>(k)], 0.0, config, state, events).status,
              CommandStatus::kOk);
  }
  Outcome out;
  for (int k = 200; k < 260 && out.safe_after < 0.0; ++k) {
    SensorFrame f = stream[static_cast<std::size_t>(k)];
    spoil(f);
    events.size = 0;
    const CommandFrame c = handleFrame(f, 0.0, config, state, events);
    out.any_ok |= c.status == CommandStatus::kOk;
    if (c.status == CommandStatus::kSafe) out.safe_after = (k - 199) * kPeriod;
  }
  return out;
}

TEST(robot_robot_limits, WithTheRobotsLimitsTheFindingsFramesGoToTheSafeState) {
  void (*const spoils[])(SensorFrame&) = {
      [](SensorFrame& f) { f.reading.z = 0.01; },
      [](SensorFrame& f) { f.reading.z = 100.0; },
      [](SensorFrame& f) { f.reading.x = 1e6; },
  };
  const char* names[] = {"z = 0.01 m", "z = 100 m", "x = 1e6 m"};
  // The finding: the loosened file's own limits answer OK.
  const LoopConfig loose = loopConfig(loosenedHardware(), 0.010, true);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(feed(loose, spoils[i]).any_ok) << names[i];
  // On the robot only a set within its limits loads, and runs with them.
  HardwareParams hw = baselineHardware();
  hw.limits = limitsOnRobot(hw, "hw.yaml", readRobotLimits(test::robotLimitsFile()),
                            test::robotLimitsFile());
  const LoopConfig robot = loopConfig(hw, 0.010, true);
  for (int i = 0; i < 3; ++i) {
    const Outcome out = feed(robot, spoils[i]);
    EXPECT_FALSE(out.any_ok) << names[i];
    EXPECT_GT(out.safe_after, 0.0) << names[i] << ": never safe";
    EXPECT_LE(out.safe_after, 0.010 + kPeriod + 1e-12) << names[i];
  }
}

TEST(robot_robot_limits, TheLoopRunsWithAStricterFileLimit) {
  // The stream's x = t passes 0.1 m at frame 200, inside the rates: only a
  // file's x_abs_max of 0.1 m, stricter than the robot's, refuses it.
  const auto unchanged = [](SensorFrame&) {};
  HardwareParams hw = baselineHardware();
  hw.limits = limitsOnRobot(hw, "hw.yaml", kenkenLimits(), "robot.yaml");
  EXPECT_LT(feed(loopConfig(hw, 0.010, true), unchanged).safe_after, 0.0);
  hw.limits.x_abs_max = 0.1;
  hw.limits = limitsOnRobot(hw, "hw.yaml", kenkenLimits(), "robot.yaml");
  EXPECT_EQ(hw.limits.x_abs_max, 0.1);
  const Outcome out = feed(loopConfig(hw, 0.010, true), unchanged);
  EXPECT_GT(out.safe_after, 0.0);
  EXPECT_LE(out.safe_after, 0.010 + 2 * kPeriod + 1e-12);
}

}  // namespace
}  // namespace hoptune::robot
