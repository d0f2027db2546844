// The safety monitor: each fault of the issue (NaN, stale, missing,
// out-of-range, out-of-order frames, and impossible jumps) is refused or
// leads to the safe state within the 10 ms watchdog.
#include "robot/safety_monitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "hardware_test_data.h"

namespace hoptune::robot {
namespace {

using test::hoppingStream;
using test::kenkenLimits;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPeriod = 0.0005;

class SafetyMonitorTest : public ::testing::Test {
 protected:
  // Feeds the first `n` frames of the stream, each at now = its time stamp.
  void feedValid(int n) {
    for (int k = 0; k < n; ++k) {
      const SensorFrame& f = stream_[static_cast<std::size_t>(k)];
      ASSERT_TRUE(checkFrame(f, f.reading.t, limits_, config_, state_).accept) << k;
    }
  }
  // The frame after the last fed one, with a field changed.
  SensorFrame next(int fed) const { return stream_[static_cast<std::size_t>(fed)]; }

  HardwareLimits limits_ = kenkenLimits();
  SafetyConfig config_;  // 10 ms watchdog
  SafetyState state_;
  std::vector<SensorFrame> stream_ = hoppingStream(2000);
};

TEST_F(SafetyMonitorTest, SmoothStreamIsAccepted) {
  feedValid(2000);
  EXPECT_FALSE(state_.safe);
  EXPECT_EQ(state_.refused, 0u);
  EXPECT_EQ(state_.missing, 0u);
}

TEST_F(SafetyMonitorTest, NonFiniteValuesAreRefusedAndNamed) {
  feedValid(10);
  const controller::SensorReading before = state_.last_valid;
  const struct {
    double controller::SensorReading::*member;
    SensorChannel channel;
  } channels[] = {
      {&controller::SensorReading::t, SensorChannel::kT},   {&controller::SensorReading::x, SensorChannel::kX},
      {&controller::SensorReading::z, SensorChannel::kZ},   {&controller::SensorReading::phi, SensorChannel::kPhi},
      {&controller::SensorReading::q1, SensorChannel::kQ1}, {&controller::SensorReading::q2, SensorChannel::kQ2},
      {&controller::SensorReading::q3, SensorChannel::kQ3}};
  std::uint64_t seq = 10;
  for (const auto& c : channels) {
    for (const double bad : {kNaN, std::numeric_limits<double>::infinity()}) {
      SensorFrame f = next(10);
      f.seq = ++seq;
      f.reading.*(c.member) = bad;
      const FrameVerdict v = checkFrame(f, 0.0046, limits_, config_, state_);
      EXPECT_FALSE(v.accept);
      EXPECT_EQ(v.event, SafetyEvent::kNonFinite);
      EXPECT_EQ(v.channel, c.channel);
    }
  }
  EXPECT_EQ(state_.last_valid.q1, before.q1);  // the bad frames left no trace
  EXPECT_FALSE(state_.safe);
}

TEST_F(SafetyMonitorTest, StaleAndOutOfOrderSequenceNumbersAreRefused) {
  feedValid(10);  // seq 1..10
  SensorFrame repeat = stream_[9];
  FrameVerdict v = checkFrame(repeat, 0.0046, limits_, config_, state_);
  EXPECT_FALSE(v.accept);
  EXPECT_EQ(v.event, SafetyEvent::kStaleSequence);
  SensorFrame late = stream_[4];
  v = checkFrame(late, 0.0047, limits_, config_, state_);
  EXPECT_FALSE(v.accept);
  EXPECT_EQ(v.event, SafetyEvent::kOutOfOrder);
  // A newer seq with an old time stamp is out of order too.
  SensorFrame old_time = stream_[4];
  old_time.seq = 11;
  v = checkFrame(old_time, 0.0048, limits_, config_, state_);
  EXPECT_EQ(v.event, SafetyEvent::kTimeNotIncreasing);
  // The stream goes on.
  SensorFrame f = stream_[11];
  f.seq = 12;
  EXPECT_TRUE(checkFrame(f, f.reading.t, limits_, config_, state_).accept);
}

// A forged or corrupted seq far ahead (one frame with seq 2^64 - 1) must
// not make every later frame of the robot "out of order": it is refused as
// implausible and leaves the newest seq where it was.
TEST_F(SafetyMonitorTest, ASeqFarAheadIsRefusedAndDoesNotMoveTheNewest) {
  feedValid(10);  // seq 1..10
  SensorFrame forged = stream_[10];
  forged.seq = std::numeric_limits<std::uint64_t>::max();
  FrameVerdict v = checkFrame(forged, forged.reading.t, limits_, config_, state_);
  EXPECT_FALSE(v.accept);
  EXPECT_EQ(v.event, SafetyEvent::kSequenceJump);
  EXPECT_EQ(state_.newest_seq, 10u);
  EXPECT_EQ(state_.missing, 0u);
  // The robot's next frame is taken.
  v = checkFrame(stream_[10], stream_[10].reading.t, limits_, config_, state_);
  EXPECT_TRUE(v.accept);
  EXPECT_EQ(v.event, SafetyEvent::kNone);
  EXPECT_FALSE(state_.safe);
}

// The window's edge: a seq exactly sequence_window ahead is a (long) gap, one
// more is refused.
TEST_F(SafetyMonitorTest, TheSequenceWindowIsInclusive) {
  feedValid(10);
  SensorFrame f = stream_[10];
  f.seq = 10 + config_.sequence_window + 1;
  EXPECT_EQ(checkFrame(f, f.reading.t, limits_, config_, state_).event, SafetyEvent::kSequenceJump);
  f.seq = 10 + config_.sequence_window;
  const FrameVerdict v = checkFrame(f, f.reading.t, limits_, config_, state_);
  EXPECT_TRUE(v.accept);
  EXPECT_EQ(v.event, SafetyEvent::kSequenceGap);
  EXPECT_EQ(v.missing, config_.sequence_window - 1);
  EXPECT_EQ(state_.newest_seq, 10 + config_.sequence_window);
}

// Before the first valid frame there is no sequence reference: a refused
// frame (here NaN, with a far-future seq) sets none, so it cannot make the
// robot's first frames stale or out of order.
TEST_F(SafetyMonitorTest, BeforeTheFirstValidFrameARefusedFrameSetsNoReference) {
  SensorFrame forged = stream_[0];
  forged.seq = std::numeric_limits<std::uint64_t>::max();
  forged.reading.q1 = kNaN;
  EXPECT_EQ(checkFrame(forged, 0.0, limits_, config_, state_).event, SafetyEvent::kNonFinite);
  EXPECT_FALSE(state_.have_valid);
  EXPECT_EQ(state_.newest_seq, 0u);
  feedValid(3);  // seq 1, 2, 3
  EXPECT_EQ(state_.newest_seq, 3u);
  EXPECT_EQ(state_.missing, 0u);
}

TEST_F(SafetyMonitorTest, OutOfRangeValuesAreRefused) {
  feedValid(10);
  const struct {
    double controller::SensorReading::*member;
    double value;
    SensorChannel channel;
  } cases[] = {{&controller::SensorReading::x, 2000.0, SensorChannel::kX},
               {&controller::SensorReading::z, -0.2, SensorChannel::kZ},
               {&controller::SensorReading::z, 1.6, SensorChannel::kZ},
               {&controller::SensorReading::phi, 3.2, SensorChannel::kPhi},
               {&controller::SensorReading::q1, 0.5236 + 0.31, SensorChannel::kQ1},
               {&controller::SensorReading::q2, 0.0, SensorChannel::kQ2},  // knee_max −0.58 + 0.3
               {&controller::SensorReading::q3, -3.0, SensorChannel::kQ3}};
  std::uint64_t seq = 10;
  for (const auto& c : cases) {
    SensorFrame f = next(10);
    f.seq = ++seq;
    f.reading.*(c.member) = c.value;
    const FrameVerdict v = checkFrame(f, 0.005, limits_, config_, state_);
    EXPECT_FALSE(v.accept);
    EXPECT_EQ(v.event, SafetyEvent::kOutOfRange);
    EXPECT_EQ(v.channel, c.channel);
    EXPECT_EQ(v.value, c.value);
  }
}

TEST_F(SafetyMonitorTest, ImpossibleJumpsAreRefused) {
  feedValid(10);
  SensorFrame f = next(10);
  // 0.2 rad in 0.5 ms is 400 rad/s, twice the joint_rate_max.
  f.reading.q2 = state_.last_valid.q2 + 0.2;
  FrameVerdict v = checkFrame(f, f.reading.t, limits_, config_, state_);
  EXPECT_EQ(v.event, SafetyEvent::kJump);
  EXPECT_EQ(v.channel, SensorChannel::kQ2);
  // 0.05 rad is plausible after two periods (100 rad/s).
  f = stream_[11];
  f.reading.q2 = state_.last_valid.q2 + 0.05;
  v = checkFrame(f, f.reading.t, limits_, config_, state_);
  EXPECT_TRUE(v.accept);
  EXPECT_EQ(v.event, SafetyEvent::kNone);  // frame 11 came, it was refused: no gap
}

TEST_F(SafetyMonitorTest, GapsAreCountedAndAccepted) {
  feedValid(10);
  const FrameVerdict v = checkFrame(stream_[13], stream_[13].reading.t, limits_, config_, state_);
  EXPECT_TRUE(v.accept);
  EXPECT_EQ(v.event, SafetyEvent::kSequenceGap);
  EXPECT_EQ(v.missing, 3u);
  EXPECT_EQ(state_.missing, 3u);
}

TEST_F(SafetyMonitorTest, WatchdogTripsAfterTenMillisecondsWithoutAValidFrame) {
  EXPECT_FALSE(checkWatchdog(100.0, config_, state_));  // unarmed before the first frame
  feedValid(10);
  const double last = stream_[9].reading.t;
  EXPECT_DOUBLE_EQ(watchdogDeadline(config_, state_), last + 0.010);
  EXPECT_FALSE(checkWatchdog(last + 0.0099, config_, state_));
  EXPECT_TRUE(checkWatchdog(last + 0.0101, config_, state_));
  EXPECT_TRUE(state_.safe);
  EXPECT_EQ(state_.safe_reason, SafetyEvent::kWatchdog);
  EXPECT_TRUE(std::isinf(watchdogDeadline(config_, state_)));
  // Latched: a valid frame does not bring the robot back.
  EXPECT_FALSE(checkFrame(stream_[10], last + 0.011, limits_, config_, state_).accept);
  EXPECT_TRUE(state_.safe);
}

TEST_F(SafetyMonitorTest, PersistentBadFramesReachTheSafeStateWithinTheWatchdog) {
  // NaN frames every 0.5 ms after the last valid one: refused one by one,
  // then the safe state no later than 10 ms + one period after it.
  feedValid(10);
  const double last = stream_[9].reading.t;
  double safe_at = -1.0;
  for (int k = 1; k <= 40 && safe_at < 0.0; ++k) {
    SensorFrame f = stream_[static_cast<std::size_t>(9 + k)];
    f.reading.q1 = kNaN;
    const double now = last + k * kPeriod;
    const FrameVerdict v = checkFrame(f, now, limits_, config_, state_);
    EXPECT_FALSE(v.accept);
    if (state_.safe) safe_at = now;
  }
  ASSERT_GT(safe_at, 0.0);
  EXPECT_GT(safe_at - last, 0.010);
  EXPECT_LE(safe_at - last, 0.010 + kPeriod + 1e-12);
}

TEST_F(SafetyMonitorTest, TimeStampGapBeyondTheWatchdogIsTheSafeState) {
  // Frames lost for 10.5 ms by the robot's own clock: the next frame finds
  // the gap even if it arrives at once (now does not move).
  feedValid(10);
  SensorFrame f = stream_[9 + 21];
  const FrameVerdict v = checkFrame(f, stream_[9].reading.t, limits_, config_, state_);
  EXPECT_FALSE(v.accept);
  EXPECT_TRUE(v.entered_safe);
  EXPECT_EQ(state_.safe_reason, SafetyEvent::kWatchdog);
  EXPECT_EQ(v.missing, 20u);
}

TEST(robot_safety_monitor, SaturateClampsAndZeroesNonFinite) {
  const controller::CurrentCommand c = saturate({0.02, -0.03}, 0.01, 0.008);
  EXPECT_EQ(c.i1, 0.01);
  EXPECT_EQ(c.i2, -0.008);
  const controller::CurrentCommand d = saturate({kNaN, 0.004}, 0.01, 0.01);
  EXPECT_EQ(d.i1, 0.0);
  EXPECT_EQ(d.i2, 0.004);
  EXPECT_EQ(saturate({-std::numeric_limits<double>::infinity(), 0}, 0.01, 0.01).i1, 0.0);
}

}  // namespace
}  // namespace hoptune::robot
