// The robot loop: valid frames give exactly controller::step()'s commands,
// every FSM transition and safety event is logged, faults injected as
// datagrams lead to held (saturated) commands or the safe state within the
// 10 ms watchdog, and a pass allocates nothing on the heap.
#include "robot/robot_loop.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include "hardware_test_data.h"

// Counts every allocation of this test program (the replaceable global
// operator new), so that a test can assert that a stretch of code makes
// none.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace hoptune::robot {
namespace {

using test::baselineHardware;
using test::hoppingStream;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPeriod = 0.0005;

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string line(const LoopEvent& e) {
  char buffer[256];
  formatEvent(e, buffer, sizeof buffer);
  return buffer;
}

class RobotLoopTest : public ::testing::Test {
 protected:
  RobotLoopTest() : config_(loopConfig(baselineHardware(), 0.010, true)) {
    state_ = initialLoopState(config_);
  }

  // Sends one frame as a datagram; returns whether a reply came.
  bool send(const SensorFrame& f) {
    SensorFrameBytes bytes;
    encodeSensorFrame(f, bytes);
    events_.size = 0;
    const bool replied =
        handleDatagram(bytes.data(), bytes.size(), 0.0, config_, state_, reply_, events_);
    for (std::size_t i = 0; i < events_.size; ++i) log_.push_back(line(events_.items[i]));
    return replied;
  }
  void sendValid(int n) {
    for (int k = 0; k < n; ++k) {
      ASSERT_TRUE(send(stream_[static_cast<std::size_t>(sent_)]));
      ASSERT_EQ(reply_.status, CommandStatus::kOk) << sent_;
      ++sent_;
    }
  }
  bool logged(const std::string& part) const {
    for (const std::string& l : log_)
      if (l.find(part) != std::string::npos) return true;
    return false;
  }
  void expectSaturated(const CommandFrame& c) const {
    EXPECT_LE(std::abs(c.command.i1), config_.params.i1_max);
    EXPECT_LE(std::abs(c.command.i2), config_.params.i2_max);
  }

  LoopConfig config_;
  LoopState state_;
  LoopEvents events_;
  CommandFrame reply_;
  std::vector<std::string> log_;
  std::vector<SensorFrame> stream_ = hoppingStream(4000);
  int sent_ = 0;
};

TEST_F(RobotLoopTest, ValidFramesGiveExactlyTheControllersCommands) {
  controller::FsmState direct = initialState(config_.params);
  int transitions = 0;
  for (const SensorFrame& f : stream_) {
    const controller::Phase before = direct.phase;
    const controller::CurrentCommand expected = step(f.reading, config_.params, direct);
    transitions += direct.phase != before;
    ASSERT_TRUE(send(f));
    ASSERT_EQ(reply_.status, CommandStatus::kOk) << f.seq;
    ASSERT_EQ(reply_.seq, f.seq);
    ASSERT_TRUE(sameBits(reply_.t, f.reading.t));
    ASSERT_TRUE(sameBits(reply_.command.i1, expected.i1)) << f.seq;
    ASSERT_TRUE(sameBits(reply_.command.i2, expected.i2)) << f.seq;
    ASSERT_EQ(reply_.phase, static_cast<std::uint8_t>(direct.phase));
  }
  EXPECT_NE(direct.phase, controller::Phase::kFallen);
  // Every transition is one log line, e.g. "... fsm td_pos SWING->HOLD".
  EXPECT_GE(transitions, 8);
  EXPECT_EQ(static_cast<int>(log_.size()), transitions);
  EXPECT_TRUE(logged(" fsm lift_off "));
  EXPECT_TRUE(logged("->SWING"));
}

TEST_F(RobotLoopTest, SingleBadFramesAreHeldWithTheLastSaturatedCommand) {
  sendValid(100);
  const CommandFrame last_ok = reply_;
  auto expectHeld = [&](SafetyEvent event, const char* text) {
    EXPECT_EQ(reply_.status, CommandStatus::kHeld) << text;
    EXPECT_EQ(reply_.event, static_cast<std::uint8_t>(event)) << text;
    EXPECT_TRUE(sameBits(reply_.command.i1, last_ok.command.i1)) << text;
    EXPECT_TRUE(sameBits(reply_.command.i2, last_ok.command.i2)) << text;
    expectSaturated(reply_);
    EXPECT_TRUE(logged(text)) << text;
  };
  ASSERT_TRUE(send(stream_[99]));  // seq 100 again
  EXPECT_EQ(reply_.seq, 100u);     // the echo names the frame answered
  expectHeld(SafetyEvent::kStaleSequence, "safety stale_sequence");
  SensorFrame nan_frame = stream_[100];
  nan_frame.reading.q1 = kNaN;
  ASSERT_TRUE(send(nan_frame));
  expectHeld(SafetyEvent::kNonFinite, "safety non_finite channel=q1 value=nan -> HELD");
  ASSERT_TRUE(send(stream_[49]));
  expectHeld(SafetyEvent::kOutOfOrder, "safety out_of_order");
  SensorFrame range = stream_[101];
  range.reading.z = 2.0;
  ASSERT_TRUE(send(range));
  expectHeld(SafetyEvent::kOutOfRange, "safety out_of_range channel=z value=2 -> HELD");
  SensorFrame jump = stream_[102];
  jump.reading.phi += 0.5;
  ASSERT_TRUE(send(jump));
  expectHeld(SafetyEvent::kJump, "safety jump channel=phi");
  // The stream resumes.
  ASSERT_TRUE(send(stream_[103]));
  EXPECT_EQ(reply_.status, CommandStatus::kOk);
  EXPECT_FALSE(state_.safety.safe);
}

// Each persistent fault, injected as datagrams every 0.5 ms, ends in the
// safe state within 10 ms (plus the one period it takes to notice) of the
// last valid frame; everything after it is zero.
TEST_F(RobotLoopTest, PersistentFaultsReachTheSafeStateWithinTenMilliseconds) {
  enum Fault { kNan, kStale, kOutOfRange, kOutOfOrder, kMissing };
  for (const Fault fault : {kNan, kStale, kOutOfRange, kOutOfOrder, kMissing}) {
    SCOPED_TRACE(fault);
    state_ = initialLoopState(config_);
    sent_ = 0;
    sendValid(200);
    const double last_valid = stream_[199].reading.t;
    double safe_at = -1.0;
    for (int k = 1; k <= 60 && safe_at < 0.0; ++k) {
      SensorFrame f = stream_[static_cast<std::size_t>(199 + k)];
      switch (fault) {
        case kNan: f.reading.x = kNaN; break;
        case kStale: f = stream_[199]; break;
        case kOutOfRange: f.reading.q3 = 1.0; break;
        case kOutOfOrder: f = stream_[static_cast<std::size_t>(199 - k)]; break;
        case kMissing: f = stream_[199 + 21]; break;  // 20 frames lost
      }
      ASSERT_TRUE(send(f));
      expectSaturated(reply_);
      if (reply_.status == CommandStatus::kSafe) {
        safe_at = fault == kMissing ? f.reading.t : last_valid + k * kPeriod;
      } else {
        EXPECT_EQ(reply_.status, CommandStatus::kHeld);
      }
    }
    ASSERT_GT(safe_at, 0.0) << "never reached the safe state";
    EXPECT_LE(safe_at - last_valid, 0.010 + kPeriod + 1e-12);
    EXPECT_EQ(state_.safety.safe_reason, SafetyEvent::kWatchdog);
    EXPECT_TRUE(logged("safety watchdog no valid frame for"));
    EXPECT_EQ(reply_.command.i1, 0.0);
    EXPECT_EQ(reply_.command.i2, 0.0);
    // Latched: valid frames now get zero currents too.
    ASSERT_TRUE(send(stream_[1000]));
    EXPECT_EQ(reply_.status, CommandStatus::kSafe);
    EXPECT_EQ(reply_.command.i1, 0.0);
  }
}

TEST(robot_robot_loop, WallClockWatchdogBetweenFramesSendsASafeCommand) {
  const LoopConfig config = loopConfig(baselineHardware(), 0.010, false);
  LoopState state = initialLoopState(config);
  LoopEvents events;
  CommandFrame reply;
  const std::vector<SensorFrame> stream = hoppingStream(10);
  for (const SensorFrame& f : stream) handleFrame(f, 5.0 + f.reading.t, config, state, events);
  const double last = 5.0 + stream.back().reading.t;
  EXPECT_DOUBLE_EQ(watchdogDeadline(config.safety, state.safety), last + 0.010);
  EXPECT_FALSE(handleIdle(last + 0.009, config, state, reply, events));
  events.size = 0;
  ASSERT_TRUE(handleIdle(last + 0.0101, config, state, reply, events));
  EXPECT_EQ(reply.status, CommandStatus::kSafe);
  EXPECT_EQ(reply.seq, stream.back().seq);
  EXPECT_EQ(reply.command.i1, 0.0);
  EXPECT_EQ(reply.command.i2, 0.0);
  ASSERT_EQ(events.size, 1u);
  EXPECT_NE(line(events.items[0]).find("watchdog no valid frame for 10.1"), std::string::npos)
      << line(events.items[0]);
  EXPECT_FALSE(handleIdle(last + 1.0, config, state, reply, events));  // once
}

// The watchdog can trip while an undecodable datagram is being handled (a
// stream of garbage that keeps the socket busy past the deadline): the
// safe command must still go out, on that pass, since no idle pass may
// follow.
TEST(robot_robot_loop, WatchdogTrippingOnAnUndecodableDatagramSendsTheSafeCommand) {
  const LoopConfig config = loopConfig(baselineHardware(), 0.010, false);
  LoopState state = initialLoopState(config);
  LoopEvents events;
  CommandFrame reply;
  const std::vector<SensorFrame> stream = hoppingStream(10);
  for (const SensorFrame& f : stream) handleFrame(f, 5.0 + f.reading.t, config, state, events);
  const double last = 5.0 + stream.back().reading.t;
  const std::uint8_t garbage[7] = {1, 2, 3, 4, 5, 6, 7};
  events.size = 0;
  EXPECT_FALSE(handleDatagram(garbage, sizeof garbage, last + 0.009, config, state, reply, events));
  events.size = 0;
  ASSERT_TRUE(handleDatagram(garbage, sizeof garbage, last + 0.0101, config, state, reply, events));
  EXPECT_EQ(reply.status, CommandStatus::kSafe);
  EXPECT_EQ(reply.seq, stream.back().seq);  // the newest seq, the t of the last valid frame
  EXPECT_EQ(reply.t, stream.back().reading.t);
  EXPECT_EQ(reply.event, static_cast<std::uint8_t>(SafetyEvent::kWatchdog));
  EXPECT_EQ(reply.command.i1, 0.0);
  EXPECT_EQ(reply.command.i2, 0.0);
  EXPECT_EQ(state.replies_safe, 1u);
  ASSERT_EQ(events.size, 2u);
  EXPECT_NE(line(events.items[1]).find("watchdog no valid frame for 10.1"), std::string::npos)
      << line(events.items[1]);
  // Once: later garbage is dropped without a reply again.
  EXPECT_FALSE(handleDatagram(garbage, sizeof garbage, last + 0.02, config, state, reply, events));
}

TEST_F(RobotLoopTest, FrameClockWatchdogTrippingOnGarbageSendsTheSafeCommand) {
  sendValid(10);
  // On the frame clock each undecodable datagram is one 0.5 ms period: the
  // 20th after the last valid frame is at exactly 10 ms, a sum of twenty
  // 0.5 ms steps that rounding may put either side of the strict "more
  // than 10 ms", so the 20th or the 21st trips the watchdog.
  const std::uint8_t garbage[3] = {0xAB, 0xCD, 0xEF};
  int replies = 0;
  for (int k = 1; k <= 30; ++k) {
    events_.size = 0;
    if (handleDatagram(garbage, sizeof garbage, 0.0, config_, state_, reply_, events_)) {
      ++replies;
      EXPECT_GE(k, 20);
      EXPECT_LE(k, 21);
      EXPECT_EQ(reply_.status, CommandStatus::kSafe);
      EXPECT_EQ(reply_.seq, 10u);
    }
  }
  EXPECT_EQ(replies, 1);
  EXPECT_TRUE(state_.safety.safe);
}

TEST_F(RobotLoopTest, AStopSignalIsTheSafeStateAndASafeCommandForTheRobot) {
  sendValid(30);
  events_.size = 0;
  const CommandFrame c = handleStop(0.0, 15, config_, state_, events_);
  EXPECT_EQ(c.status, CommandStatus::kSafe);
  EXPECT_EQ(c.seq, 30u);  // the newest seq, the t of the last valid frame
  EXPECT_EQ(c.t, stream_[29].reading.t);
  EXPECT_EQ(c.event, static_cast<std::uint8_t>(SafetyEvent::kStopped));
  EXPECT_EQ(c.command.i1, 0.0);
  EXPECT_EQ(c.command.i2, 0.0);
  EXPECT_TRUE(state_.safety.safe);
  EXPECT_EQ(state_.safety.safe_reason, SafetyEvent::kStopped);
  EXPECT_EQ(state_.replies_safe, 0u);  // not an answer to a frame
  ASSERT_EQ(events_.size, 1u);
  EXPECT_NE(line(events_.items[0]).find(" seq=30 t="), std::string::npos);
  EXPECT_NE(line(events_.items[0]).find(" safety stopped signal=15 -> SAFE"), std::string::npos)
      << line(events_.items[0]);
  // Already safe: the reason stays.
  LoopState fallen = initialLoopState(config_);
  enterSafeState(SafetyEvent::kFall, 0.0, fallen.safety);
  EXPECT_EQ(handleStop(0.0, 2, config_, fallen, events_).event,
            static_cast<std::uint8_t>(SafetyEvent::kFall));
}

TEST_F(RobotLoopTest, FallDetectedByTheControllerIsTheSafeState) {
  sendValid(100);
  // The hip sinks at 1 m/s until z < fall_z_min.
  for (int k = 100; k < 800 && !state_.safety.safe; ++k) {
    SensorFrame f = stream_[static_cast<std::size_t>(k)];
    f.reading.z = stream_[99].reading.z - (k - 99) * kPeriod * 1.0;
    ASSERT_TRUE(send(f));
  }
  ASSERT_TRUE(state_.safety.safe);
  EXPECT_EQ(state_.safety.safe_reason, SafetyEvent::kFall);
  EXPECT_EQ(reply_.status, CommandStatus::kSafe);
  EXPECT_EQ(reply_.phase, static_cast<std::uint8_t>(controller::Phase::kFallen));
  EXPECT_TRUE(logged("fsm fall "));
  EXPECT_TRUE(logged("safety fall hip_too_low -> SAFE"));
}

TEST_F(RobotLoopTest, UndecodableDatagramsGetNoReplyAndAreLogged) {
  sendValid(10);
  SensorFrameBytes bytes;
  encodeSensorFrame(stream_[10], bytes);
  bytes[30] ^= 0x01;
  events_.size = 0;
  EXPECT_FALSE(handleDatagram(bytes.data(), bytes.size(), 0.0, config_, state_, reply_, events_));
  ASSERT_EQ(events_.size, 1u);
  EXPECT_NE(line(events_.items[0]).find("safety decode_error bad_crc (76 bytes dropped)"),
            std::string::npos);
  EXPECT_FALSE(handleDatagram(bytes.data(), 3, 0.0, config_, state_, reply_, events_));
  EXPECT_EQ(state_.decode_errors, 2u);
}

TEST_F(RobotLoopTest, APassAllocatesNothing) {
  sendValid(1);  // warm-up outside the count
  log_.reserve(100000);
  char buffer[256];
  const long before = g_allocations.load();
  for (int k = 1; k < 4000; ++k) {
    SensorFrame f = stream_[static_cast<std::size_t>(k)];
    if (k % 97 == 0) f.reading.q2 = kNaN;  // refusals take the same path
    SensorFrameBytes bytes;
    encodeSensorFrame(f, bytes);
    events_.size = 0;
    handleDatagram(bytes.data(), bytes.size(), 0.0, config_, state_, reply_, events_);
    CommandFrameBytes out;
    encodeCommandFrame(reply_, out);
    for (std::size_t i = 0; i < events_.size; ++i)
      formatEvent(events_.items[i], buffer, sizeof buffer);
  }
  const long allocations = g_allocations.load() - before;
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(state_.replies_held, 30u);
}

}  // namespace
}  // namespace hoptune::robot
