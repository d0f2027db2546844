#include "sim/input_schedule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "test_util.h"

namespace hoptune::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Schedules are a few flops on O(1e-2) A values: 1e-15 A is rounding.
constexpr double kTol = 1e-15;

using Kind = ChannelSchedule::Kind;

TEST(InputScheduleTest, ZeroAndConstant) {
  ChannelSchedule zero;
  EXPECT_EQ(zero.kind, Kind::kZero);
  ChannelSchedule constant;
  constant.kind = Kind::kConstant;
  constant.value = 0.004;
  for (double t : {0.0, 0.3, 10.0}) {
    EXPECT_EQ(zero.at(t), 0.0);
    EXPECT_EQ(constant.at(t), 0.004);
  }
}

TEST(InputScheduleTest, StepSwitchesAtItsTime) {
  ChannelSchedule step;
  step.kind = Kind::kStep;
  step.before = -0.002;
  step.value = 0.005;
  step.step_time = 0.25;
  EXPECT_EQ(step.at(0.0), -0.002);
  EXPECT_EQ(step.at(std::nextafter(0.25, 0.0)), -0.002);
  EXPECT_EQ(step.at(0.25), 0.005);  // the new value from the step time on
  EXPECT_EQ(step.at(3.0), 0.005);
}

TEST(InputScheduleTest, SineHasItsAmplitudeFrequencyAndOffset) {
  ChannelSchedule sine;
  sine.kind = Kind::kSine;
  sine.amplitude = 0.003;
  sine.frequency = 4.0;
  sine.offset = 0.001;
  const double period = 1.0 / sine.frequency;
  EXPECT_NEAR(sine.at(0.0), 0.001, kTol);
  EXPECT_NEAR(sine.at(period / 4), 0.004, kTol);
  EXPECT_NEAR(sine.at(3 * period / 4), -0.002, kTol);
  EXPECT_NEAR(sine.at(0.1), 0.001 + 0.003 * std::sin(2 * kPi * 4.0 * 0.1), kTol);
  EXPECT_NEAR(sine.at(0.1 + 5 * period), sine.at(0.1), 1e-13);  // periodic (t grows: looser)
}

TEST(InputScheduleTest, OpenLoopScheduleRoutesHipAndKnee) {
  ChannelSchedule hip, knee;
  hip.kind = Kind::kConstant;
  hip.value = 0.006;
  knee.kind = Kind::kStep;
  knee.value = -0.003;
  knee.step_time = 0.5;
  OpenLoopSchedule s(hip, knee);
  EXPECT_EQ(s.at(0.1).i1, 0.006);
  EXPECT_EQ(s.at(0.1).i2, 0.0);
  EXPECT_EQ(s.at(0.7).i2, -0.003);
  // As an InputSource it is sampled at the reading's time stamp.
  controller::SensorReading r;
  r.t = 0.7;
  const controller::CurrentCommand c = s.update(r);
  EXPECT_EQ(c.i1, 0.006);
  EXPECT_EQ(c.i2, -0.003);
}

TEST(InputScheduleTest, CsvInterpolatesLinearlyAndHoldsBeyondTheEnds) {
  const std::string path = test::writeTemp("schedule.csv",
                                           "# current schedule\n"
                                           "t, i1, i2\n"
                                           "\n"
                                           "0.1,0,0.002\n"
                                           "0.3,0.004,-0.002\n"
                                           "0.4,0.004,0.001\n");
  const OpenLoopSchedule s = OpenLoopSchedule::fromCsv(path);
  // Before the first row: held at the first row.
  EXPECT_EQ(s.at(0.0).i1, 0.0);
  EXPECT_EQ(s.at(0.0).i2, 0.002);
  // Rows themselves.
  EXPECT_NEAR(s.at(0.1).i2, 0.002, kTol);
  EXPECT_NEAR(s.at(0.3).i1, 0.004, kTol);
  EXPECT_NEAR(s.at(0.3).i2, -0.002, kTol);
  // Linear in between: a quarter of the way from 0.1 to 0.3.
  EXPECT_NEAR(s.at(0.15).i1, 0.001, kTol);
  EXPECT_NEAR(s.at(0.15).i2, 0.001, kTol);
  EXPECT_NEAR(s.at(0.35).i2, -0.0005, kTol);
  // After the last row: held.
  EXPECT_EQ(s.at(0.4).i2, 0.001);
  EXPECT_EQ(s.at(9.0).i1, 0.004);
  EXPECT_EQ(s.at(9.0).i2, 0.001);
}

TEST(InputScheduleTest, CsvAcceptsWindowsLineEndings) {
  const std::string path =
      test::writeTemp("crlf.csv", "t,i1,i2\r\n0,0.001,0\r\n1,0.003,0.002\r\n");
  const OpenLoopSchedule s = OpenLoopSchedule::fromCsv(path);
  EXPECT_NEAR(s.at(0.5).i1, 0.002, kTol);
  EXPECT_NEAR(s.at(0.5).i2, 0.001, kTol);
}

/// The message of the std::runtime_error fromCsv raises for `text`, with
/// the file's path.
std::string csvError(const std::string& name, const std::string& text, std::string* path) {
  *path = test::writeTemp(name, text);
  try {
    OpenLoopSchedule::fromCsv(*path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << name << " was accepted";
  return "";
}

void expectMentions(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' missing from: " << message;
}

TEST(InputScheduleTest, CsvErrorsNameFileAndLine) {
  std::string path, msg;
  msg = csvError("bad_header.csv", "time,i1,i2\n0,0,0\n", &path);
  expectMentions(msg, path + ":1");
  expectMentions(msg, "header");
  // Line numbers count every physical line, comments and blanks included.
  msg = csvError("bad_number.csv", "# c\nt,i1,i2\n0,0,0\n\n0.1,abc,0\n", &path);
  expectMentions(msg, path + ":5");
  expectMentions(msg, "column 2");
  expectMentions(msg, "abc");
  msg = csvError("short_row.csv", "t,i1,i2\n0,0,0\n0.1,0.002\n", &path);
  expectMentions(msg, path + ":3");
  msg = csvError("not_increasing.csv", "t,i1,i2\n0,0,0\n0.2,0,0\n0.2,1,1\n", &path);
  expectMentions(msg, path + ":4");
  expectMentions(msg, "increase");
  msg = csvError("non_finite.csv", "t,i1,i2\n0,0,0\n0.1,inf,0\n", &path);
  expectMentions(msg, path + ":3");
  msg = csvError("empty.csv", "t,i1,i2\n", &path);
  expectMentions(msg, path);
  const std::string missing = test::tempPath("no_such_schedule.csv");
  try {
    OpenLoopSchedule::fromCsv(missing);
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const std::runtime_error& e) {
    expectMentions(e.what(), missing);
  }
}

TEST(InputScheduleTest, CsvRejectsTrailingGarbageAndExtraColumns) {
  // "0.5x" is not a number and a fourth column is not part of the format;
  // reading them as 0.5 and ignoring the column would run a schedule that
  // is not the one in the file.
  std::string path, msg;
  msg = csvError("garbage.csv", "t,i1,i2\n0,0,0\n0.1,0.002x,0\n", &path);
  expectMentions(msg, path + ":3");
  expectMentions(msg, "column 2");
  msg = csvError("extra_column.csv", "t,i1,i2\n0,0,0,7\n", &path);
  expectMentions(msg, path + ":2");
}

}  // namespace
}  // namespace hoptune::sim
