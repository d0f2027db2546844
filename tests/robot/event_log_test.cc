// The loop's log: lines written off the loop's thread, in order, after the
// header; a log that takes nothing (a full pipe nobody reads, a pipe whose
// reader is gone) neither holds up post() nor stop(), and costs counted
// lines, not the program.
#include "robot/event_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace hoptune::robot {
namespace {

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "hoptune_event_log_test_" + std::to_string(::getpid()) + "_" +
         name;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

LoopEvents transitions(int count, double now) {
  LoopEvents events;
  for (int i = 0; i < count; ++i) {
    LoopEvent& e = events.items[events.size++];
    e.kind = LoopEvent::Kind::kFsmTransition;
    e.now = now;
    e.seq = static_cast<std::uint64_t>(i);
    e.fsm_event = controller::Event::kLiftOff;
  }
  return events;
}

// A one-page pipe, full, whose read end stays open and unread.
struct FullPipe {
  FullPipe() {
    EXPECT_EQ(::pipe(fds), 0);
    ::fcntl(fds[1], F_SETPIPE_SZ, 4096);
    const int flags = ::fcntl(fds[1], F_GETFL);
    ::fcntl(fds[1], F_SETFL, flags | O_NONBLOCK);
    const char page[4096] = {};
    while (::write(fds[1], page, sizeof page) > 0) {
    }
    ::fcntl(fds[1], F_SETFL, flags);
  }
  ~FullPipe() {
    ::close(fds[0]);
    ::close(fds[1]);
  }
  std::string writeEnd() const { return "/proc/self/fd/" + std::to_string(fds[1]); }
  int fds[2] = {-1, -1};
};

// Points stderr at `fd` while it lives.
class StderrTo {
 public:
  explicit StderrTo(int fd) : saved_(::dup(STDERR_FILENO)) { ::dup2(fd, STDERR_FILENO); }
  StderrTo(const StderrTo&) = delete;
  StderrTo& operator=(const StderrTo&) = delete;
  ~StderrTo() {
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
  }

 private:
  int saved_;
};

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST(robot_event_log, WritesTheHeaderThenEveryLineInOrder) {
  const std::string path = tempPath("ordered.log");
  LogStats stats;
  {
    EventLog log(path, "# header");
    for (int pass = 0; pass < 100; ++pass) log.post(transitions(3, pass * 0.0005));
    stats = log.stop(0.05);
  }
  EXPECT_EQ(stats.written, 301u);
  EXPECT_EQ(stats.dropped, 0u);
  EXPECT_EQ(stats.suppressed, 0u);
  std::istringstream lines(readFile(path));
  std::string line;
  ASSERT_TRUE(std::getline(lines, line));
  EXPECT_EQ(line, "# header");
  int n = 0;
  while (std::getline(lines, line)) {
    EXPECT_NE(line.find(" seq=" + std::to_string(n % 3) + " "), std::string::npos) << line;
    EXPECT_NE(line.find(" fsm lift_off "), std::string::npos) << line;
    ++n;
  }
  EXPECT_EQ(n, 300);
  std::remove(path.c_str());
}

TEST(robot_event_log, RepeatedBadInputIsOneLinePerSecondAndTheRestIsCounted) {
  const std::string path = tempPath("limited.log");
  LogStats stats;
  {
    EventLog log(path, "# header");
    for (int k = 0; k < 3000; ++k) {  // 1.5 s of bad CRCs at 2 kHz
      LoopEvents events;
      LoopEvent& e = events.items[events.size++];
      e.kind = LoopEvent::Kind::kSafety;
      e.safety = SafetyEvent::kDecodeError;
      e.decode = DecodeError::kBadCrc;
      e.count = 76;
      e.now = k * 0.0005;
      log.post(events);
    }
    stats = log.stop(1.5);
  }
  const std::string text = readFile(path);
  EXPECT_NE(text.find("now=0.000000 seq=- t=- safety decode_error bad_crc (76 bytes dropped)\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("now=1.000000 seq=- t=- safety decode_error bad_crc (76 bytes dropped) "
                      "[+1999 suppressed]\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("now=1.500000 safety decode_error: 999 more suppressed\n"), std::string::npos)
      << text;
  EXPECT_EQ(stats.written, 4u);  // header, two lines, the closing count
  EXPECT_EQ(stats.suppressed, 2998u);
  std::remove(path.c_str());
}

// The log's reader stalled: post() never waits (the full queue drops and
// counts), and stop() ends on time instead of waiting for room forever.
TEST(robot_event_log, AFullPipeHoldsUpNeitherPostNorStop) {
  FullPipe pipe;
  const auto start = std::chrono::steady_clock::now();
  EventLog log(pipe.writeEnd(), "# header");
  const int kPasses = 2000;  // 8000 lines, far more than the queue holds
  for (int pass = 0; pass < kPasses; ++pass) log.post(transitions(4, pass * 0.0005));
  const LogStats stats = log.stop(1.0);
  // Generous bounds for a loaded machine: a blocking write would never end.
  EXPECT_LT(secondsSince(start), 2.0);
  EXPECT_EQ(stats.written, 0u);
  EXPECT_EQ(stats.dropped, 1u + 4u * kPasses);  // the header too
}

// The log's reader went away: each write fails with EPIPE. The logger
// thread takes no signals, so SIGPIPE does not end this test program.
TEST(robot_event_log, AClosedPipeCostsTheLinesNotTheProgram) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  ::close(fds[0]);
  LogStats stats;
  {
    const StderrTo redirected(fds[1]);
    EventLog log("", "# header");
    log.post(transitions(4, 0.0));
    stats = log.stop(0.0);
  }
  ::close(fds[1]);
  EXPECT_EQ(stats.written, 0u);
  EXPECT_EQ(stats.dropped, 5u);
}

// On stderr, a pipe gets a non-blocking description of the log's own: the
// flag does not leak into the stderr the program shares with its parent.
TEST(robot_event_log, StderrKeepsItsBlockingDescription) {
  FullPipe pipe;
  LogStats stats;
  {
    const StderrTo redirected(pipe.fds[1]);
    EventLog log("", "# header");
    log.post(transitions(2, 0.0));
    stats = log.stop(0.0);
    EXPECT_EQ(::fcntl(STDERR_FILENO, F_GETFL) & O_NONBLOCK, 0);
  }
  EXPECT_EQ(stats.written, 0u);  // the pipe was full: dropped, not waited for
  EXPECT_EQ(stats.dropped, 3u);
}

// After stop() nobody writes: a late event is dropped, and counted.
TEST(robot_event_log, AnEventAfterTheStopIsDroppedAndCounted) {
  const std::string path = tempPath("late.log");
  EventLog log(path, "# header", LogOverflow::kWait);
  EXPECT_EQ(log.stop(0.0).dropped, 0u);
  log.post(transitions(3, 0.0));
  const LogStats stats = log.stop(0.0);
  EXPECT_EQ(stats.written, 1u);
  EXPECT_EQ(stats.dropped, 3u);
  std::remove(path.c_str());
}

// A replay waits for its log instead of dropping lines.
TEST(robot_event_log, WaitModeDropsNothing) {
  const std::string path = tempPath("wait.log");
  LogStats stats;
  {
    EventLog log(path, "# header", LogOverflow::kWait);
    for (int pass = 0; pass < 2000; ++pass) log.post(transitions(4, pass * 0.0005));
    stats = log.stop(1.0);
  }
  EXPECT_EQ(stats.written, 8001u);
  EXPECT_EQ(stats.dropped, 0u);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace hoptune::robot
