// Recorded streams: sensor and command logs round-trip exactly and refuse
// malformed lines by line and column.
#include "robot/safety_monitor.h"
#include "robot/stream_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "hardware_test_data.h"

namespace hoptune::robot {
namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(robot_stream_log, SensorLogRoundTripsExactly) {
  std::vector<SensorLogRow> rows;
  for (const SensorFrame& f : test::hoppingStream(500)) {
    SensorLogRow row;
    row.seq = f.seq;
    row.reading = f.reading;
    row.has_command = true;
    row.command = {f.reading.q1 * 1e-3 / 3.0, -f.reading.q2 * 1e-3 / 7.0};
    rows.push_back(row);
  }
  rows[3].reading.x = std::numeric_limits<double>::quiet_NaN();  // faults are recordable
  rows[4].reading.z = -std::numeric_limits<double>::infinity();
  for (const bool with_commands : {false, true}) {
    const std::vector<SensorLogRow> back =
        parseSensorLog(sensorLogCsv(rows, with_commands), "log.csv");
    ASSERT_EQ(back.size(), rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      EXPECT_EQ(back[i].seq, rows[i].seq);
      EXPECT_EQ(back[i].reading.foot_switch, rows[i].reading.foot_switch);
      for (double controller::SensorReading::*m :
           {&controller::SensorReading::t, &controller::SensorReading::z, &controller::SensorReading::phi, &controller::SensorReading::q1,
            &controller::SensorReading::q2, &controller::SensorReading::q3}) {
        EXPECT_TRUE(sameBits(back[i].reading.*m, rows[i].reading.*m)) << i;
      }
      EXPECT_EQ(back[i].has_command, with_commands);
      if (with_commands) {
        EXPECT_TRUE(sameBits(back[i].command.i1, rows[i].command.i1));
        EXPECT_TRUE(sameBits(back[i].command.i2, rows[i].command.i2));
      }
    }
    EXPECT_TRUE(std::isnan(back[3].reading.x));
  }
}

TEST(robot_stream_log, CommandLogRoundTripsExactly) {
  std::vector<CommandFrame> commands(3);
  commands[0] = {1, 0.0, {1.0 / 3.0 * 1e-2, -1e-17}, CommandStatus::kOk, 4, 0};
  commands[1] = {2, 0.0005, {0.001, 0.002}, CommandStatus::kHeld, 4, 1};
  commands[2] = {3, 0.001, {0.0, 0.0}, CommandStatus::kSafe, 5, 9};
  const std::string text = commandLogCsv(commands);
  EXPECT_NE(text.find("2,0.0005,held,SWING,non_finite,0.001,0.002"), std::string::npos) << text;
  const std::vector<CommandFrame> back = parseCommandLog(text, "cmd.csv");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_TRUE(sameBits(back[0].command.i1, commands[0].command.i1));
  EXPECT_EQ(back[2].status, CommandStatus::kSafe);
  EXPECT_EQ(back[2].phase, 5);
  EXPECT_EQ(back[2].event, 9);
}

// Every safety event a loop can log reads back, the newest codes included.
TEST(robot_stream_log, CommandLogReadsEveryEventBack) {
  std::vector<CommandFrame> commands;
  for (int e = 0; e <= static_cast<int>(kLastSafetyEvent); ++e)
    commands.push_back({static_cast<std::uint64_t>(e + 1), 0.0005 * e, {0.0, 0.0},
                        CommandStatus::kHeld, 4, static_cast<std::uint8_t>(e)});
  const std::vector<CommandFrame> back = parseCommandLog(commandLogCsv(commands), "cmd.csv");
  ASSERT_EQ(back.size(), commands.size());
  for (std::size_t i = 0; i < back.size(); ++i) EXPECT_EQ(back[i].event, commands[i].event) << i;
}

TEST(robot_stream_log, MalformedLinesAreNamed) {
  auto refusal = [](const std::string& text) -> std::string {
    try {
      parseSensorLog(text, "log.csv");
    } catch (const StreamLogError& e) {
      return e.what();
    }
    return "";
  };
  const std::string header = "seq,t,x,z,phi,q1,q2,q3,foot_switch\n";
  EXPECT_NE(refusal(header + "1,0,0,0.5,0,0,0,0,2\n").find("log.csv:2: column foot_switch"),
            std::string::npos);
  EXPECT_NE(refusal(header + "1,0,0,0.5,abc,0,0,0,0\n").find("column phi: 'abc'"),
            std::string::npos);
  EXPECT_NE(refusal(header + "1,0,0\n").find("3 columns, expected 9"), std::string::npos);
  EXPECT_NE(refusal("seq,t\n1,0\n").find("header 'seq,t'"), std::string::npos);
  EXPECT_NE(refusal("# only a comment\n").find("no header"), std::string::npos);
  EXPECT_NE(refusal(header + "-1,0,0,0.5,0,0,0,0,0\n").find("column seq"), std::string::npos);
}

}  // namespace
}  // namespace hoptune::robot
