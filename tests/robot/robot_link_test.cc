// The loop's passes over the link: the robot is the sender of the first
// valid frame (or given), for good; a stranger's datagram gets no reply and
// changes nothing but the count; every command frame, the watchdog's and
// the stop's included, goes to the robot.
#include "robot/robot_link.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "hardware_test_data.h"

namespace hoptune::robot {
namespace {

using test::baselineHardware;
using test::hoppingStream;

constexpr UdpPeer kRobot{0x7F000001u, 40000};
constexpr UdpPeer kStranger{0x7F000001u, 40001};

std::string line(const LoopEvent& e) {
  char buffer[256];
  formatEvent(e, buffer, sizeof buffer);
  return buffer;
}

class RobotLinkTest : public ::testing::Test {
 protected:
  explicit RobotLinkTest(bool frame_clock = true)
      : config_(loopConfig(baselineHardware(), 0.010, frame_clock)),
        state_(initialLoopState(config_)) {}

  Outgoing send(const SensorFrame& f, const UdpPeer& from, double now = 0.0) {
    SensorFrameBytes bytes;
    encodeSensorFrame(f, bytes);
    return sendBytes(bytes.data(), bytes.size(), from, now);
  }
  Outgoing sendBytes(const std::uint8_t* data, std::size_t size, const UdpPeer& from,
                     double now = 0.0) {
    events_.size = 0;
    return serveDatagram(data, size, from, now, config_, state_, robot_, reply_, events_);
  }

  LoopConfig config_;
  LoopState state_;
  RobotPeer robot_;
  LoopEvents events_;
  CommandFrame reply_;
  std::vector<SensorFrame> stream_ = hoppingStream(200);
};

TEST_F(RobotLinkTest, TheSenderOfTheFirstValidFrameIsTheRobotForGood) {
  // Garbage and a refused frame latch nothing; the refused one is answered
  // to its sender.
  const std::uint8_t garbage[5] = {1, 2, 3, 4, 5};
  EXPECT_FALSE(sendBytes(garbage, sizeof garbage, kStranger).send);
  SensorFrame nan_frame = stream_[0];
  nan_frame.reading.q1 = std::numeric_limits<double>::quiet_NaN();
  Outgoing out = send(nan_frame, kStranger);
  EXPECT_TRUE(out.send);
  EXPECT_EQ(out.to, kStranger);
  EXPECT_EQ(reply_.status, CommandStatus::kHeld);
  EXPECT_FALSE(robot_.known);
  // The first valid frame latches its sender.
  out = send(stream_[0], kRobot);
  ASSERT_TRUE(robot_.known);
  EXPECT_EQ(robot_.address, kRobot);
  EXPECT_TRUE(out.send);
  EXPECT_EQ(out.to, kRobot);
  EXPECT_EQ(reply_.status, CommandStatus::kOk);
  ASSERT_GE(events_.size, 1u);
  EXPECT_NE(line(events_.items[events_.size - 1]).find("robot 127.0.0.1:40000 latched"),
            std::string::npos)
      << line(events_.items[events_.size - 1]);
  // From now on the other sender is a stranger, even with a valid frame.
  const LoopState before = state_;
  out = send(stream_[1], kStranger);
  EXPECT_FALSE(out.send);
  EXPECT_EQ(robot_.strangers, 1u);
  EXPECT_EQ(state_.safety.frames, before.safety.frames);
  EXPECT_EQ(state_.safety.newest_seq, before.safety.newest_seq);
  EXPECT_EQ(state_.replies_ok, before.replies_ok);
  EXPECT_EQ(state_.clock, before.clock);  // the frame clock did not move
  ASSERT_EQ(events_.size, 1u);
  EXPECT_EQ(events_.items[0].now, state_.clock);
  EXPECT_NE(line(events_.items[0]).find(" seq=- t=- safety stranger from 127.0.0.1:40001 (76 bytes "
                                        "ignored)"),
            std::string::npos)
      << line(events_.items[0]);
  // The robot's own seq 2 is not stale.
  out = send(stream_[1], kRobot);
  EXPECT_EQ(reply_.status, CommandStatus::kOk);
  EXPECT_EQ(out.to, kRobot);
}

TEST_F(RobotLinkTest, AGivenRobotIgnoresEveryoneElseFromTheStart) {
  robot_ = givenRobot(kRobot);
  EXPECT_FALSE(send(stream_[0], kStranger).send);
  EXPECT_EQ(state_.safety.frames, 0u);
  const Outgoing out = send(stream_[0], kRobot);
  EXPECT_TRUE(out.send);
  EXPECT_EQ(out.to, kRobot);
  EXPECT_EQ(reply_.status, CommandStatus::kOk);
  EXPECT_EQ(robot_.strangers, 1u);
}

TEST_F(RobotLinkTest, TheStopsSafeFrameGoesToTheRobotWhenItIsKnown) {
  events_.size = 0;
  EXPECT_FALSE(serveStop(0.0, 15, config_, state_, robot_, reply_, events_).send);
  robot_ = givenRobot(kRobot);
  const Outgoing out = serveStop(0.0, 15, config_, state_, robot_, reply_, events_);
  EXPECT_TRUE(out.send);
  EXPECT_EQ(out.to, kRobot);
  EXPECT_EQ(reply_.status, CommandStatus::kSafe);
}

class RobotLinkWallClockTest : public RobotLinkTest {
 protected:
  RobotLinkWallClockTest() : RobotLinkTest(false) {}
};

// The watchdog trips while a stranger's datagram is handled: its safe
// frame goes to the robot on that pass.
TEST_F(RobotLinkWallClockTest, AWatchdogTripOnAStrangersDatagramTellsTheRobot) {
  for (int k = 0; k < 10; ++k) send(stream_[static_cast<std::size_t>(k)], kRobot, 5.0 + k * 0.0005);
  const double last = 5.0 + 9 * 0.0005;
  EXPECT_FALSE(send(stream_[10], kStranger, last + 0.009).send);
  const Outgoing out = send(stream_[10], kStranger, last + 0.0101);
  EXPECT_TRUE(out.send);
  EXPECT_EQ(out.to, kRobot);
  EXPECT_EQ(reply_.status, CommandStatus::kSafe);
  EXPECT_EQ(reply_.seq, 10u);
  EXPECT_EQ(reply_.event, static_cast<std::uint8_t>(SafetyEvent::kWatchdog));
  EXPECT_EQ(robot_.strangers, 2u);
  // And between datagrams, to the robot too (once: it is latched).
  LoopState fresh = initialLoopState(config_);
  for (int k = 0; k < 10; ++k) {
    handleFrame(stream_[static_cast<std::size_t>(k)], 5.0 + k * 0.0005, config_, fresh, events_);
  }
  const Outgoing idle = serveIdle(last + 0.0101, config_, fresh, robot_, reply_, events_);
  EXPECT_TRUE(idle.send);
  EXPECT_EQ(idle.to, kRobot);
}

}  // namespace
}  // namespace hoptune::robot
