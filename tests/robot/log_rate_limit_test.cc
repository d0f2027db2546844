// The log's rate limit: one line per kind of safety event per second of the
// monitor's clock, the held-back ones counted on the next line and at the
// end; FSM transitions and the safe-state entries are never held back.
#include "robot/log_rate_limit.h"

#include <gtest/gtest.h>

#include <string>

namespace hoptune::robot {
namespace {

LoopEvent safety(SafetyEvent what, double now) {
  LoopEvent e;
  e.kind = LoopEvent::Kind::kSafety;
  e.safety = what;
  e.now = now;
  return e;
}

std::string line(const LoopEvent& e) {
  char buffer[256];
  formatEvent(e, buffer, sizeof buffer);
  return buffer;
}

TEST(robot_log_rate_limit, OneLinePerKindPerSecondWithTheCountOfTheOthers) {
  LogRateLimit limit;  // 1 s
  LoopEvent first = safety(SafetyEvent::kDecodeError, 10.0);
  ASSERT_TRUE(limit.admit(first));
  EXPECT_EQ(first.suppressed, 0u);
  // 2000 more within the second (a flood at 2 kHz): all held back.
  for (int k = 1; k <= 2000; ++k) {
    LoopEvent e = safety(SafetyEvent::kDecodeError, 10.0 + k * 0.0004);
    EXPECT_FALSE(limit.admit(e)) << k;
  }
  // Another kind is not held back by this one.
  LoopEvent other = safety(SafetyEvent::kNonFinite, 10.5);
  EXPECT_TRUE(limit.admit(other));
  // A second after the first line: the next line, carrying the count.
  LoopEvent next = safety(SafetyEvent::kDecodeError, 11.0);
  ASSERT_TRUE(limit.admit(next));
  EXPECT_EQ(next.suppressed, 2000u);
  next.decode = DecodeError::kBadCrc;
  next.count = 76;
  EXPECT_NE(line(next).find("safety decode_error bad_crc (76 bytes dropped) [+2000 suppressed]"),
            std::string::npos)
      << line(next);
  EXPECT_EQ(limit.suppressed(), 2000u);
}

TEST(robot_log_rate_limit, TransitionsAndSafeStateEntriesAreNeverHeldBack) {
  LogRateLimit limit;
  for (int k = 0; k < 10; ++k) {
    LoopEvent transition;
    transition.kind = LoopEvent::Kind::kFsmTransition;
    transition.now = 1.0 + k * 0.0005;
    EXPECT_TRUE(limit.admit(transition));
    for (const SafetyEvent what : {SafetyEvent::kWatchdog, SafetyEvent::kFall, SafetyEvent::kStopped}) {
      LoopEvent e = safety(what, 1.0 + k * 0.0005);
      EXPECT_TRUE(limit.admit(e)) << toString(what);
    }
  }
  EXPECT_EQ(limit.suppressed(), 0u);
}

TEST(robot_log_rate_limit, TheClosingLinesCountWhatIsStillHeldBack) {
  LogRateLimit limit;
  for (int k = 0; k < 5; ++k) {
    LoopEvent stale = safety(SafetyEvent::kStaleSequence, 2.0 + k * 0.001);
    limit.admit(stale);
    LoopEvent crc = safety(SafetyEvent::kDecodeError, 2.0 + k * 0.001);
    limit.admit(crc);
  }
  LoopEvent closing[4];
  ASSERT_EQ(limit.closing(3.5, closing, 4), 2u);
  EXPECT_EQ(line(closing[0]), "now=3.500000 safety stale_sequence: 4 more suppressed");
  EXPECT_EQ(line(closing[1]), "now=3.500000 safety decode_error: 4 more suppressed");
  EXPECT_EQ(limit.closing(3.6, closing, 4), 0u);  // cleared
  EXPECT_EQ(limit.suppressed(), 8u);
}

}  // namespace
}  // namespace hoptune::robot
