// hoptune-controller as a program: its footprint (ldd), its refusal of bad
// parameter files, and fault injection through the UDP protocol: NaN,
// stale, missing, out-of-range, out-of-order and undecodable frames each
// lead to saturated (held) commands or to the safe state within 10 ms.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "../robot/hardware_test_data.h"
#include "robot/frame_protocol.h"
#include "robot/hardware_params.h"
#include "robot/safety_monitor.h"
#include "running_controller.h"

namespace hoptune::apps::test {
namespace {

namespace ctl = hoptune::controller;
namespace robot = hoptune::robot;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPeriod = 0.0005;

// The hardware file of the baseline with Kenken's limits.
std::string hardwareFile() {
  static const std::string path = [] {
    const std::string p = tempPath("binary_hw.yaml");
    std::ofstream(p) << robot::hardwareParamsToText(robot::test::baselineHardware());
    return p;
  }();
  return path;
}

// A test-side robot: sends sensor frames, reads command frames.
class Robot {
 public:
  explicit Robot(const robot::UdpPeer& controller)
      : socket_({0x7F000001u, 0}), controller_(controller) {}
  /// On a socket bound before the controller started (for --robot).
  Robot(robot::UdpSocket socket, const robot::UdpPeer& controller)
      : socket_(std::move(socket)), controller_(controller) {}

  robot::UdpPeer address() const { return socket_.local(); }

  void send(const robot::SensorFrame& frame) {
    robot::SensorFrameBytes bytes;
    robot::encodeSensorFrame(frame, bytes);
    ASSERT_TRUE(socket_.send(bytes.data(), bytes.size(), controller_));
  }
  void sendRaw(const std::vector<std::uint8_t>& bytes) {
    socket_.send(bytes.data(), bytes.size(), controller_);
  }
  /// The next command frame, or nothing within `timeout_s`.
  std::optional<robot::CommandFrame> receive(double timeout_s = 5.0) {
    std::uint8_t buffer[256];
    robot::UdpPeer from;
    const long n = socket_.receive(buffer, sizeof buffer, timeout_s, from);
    if (n < 0) return std::nullopt;
    robot::CommandFrame c;
    if (robot::decodeCommandFrame(buffer, static_cast<std::size_t>(n), c) != robot::DecodeError::kNone) {
      ADD_FAILURE() << "undecodable reply";
      return std::nullopt;
    }
    return c;
  }
  /// Nothing at all within `timeout_s`.
  bool silent(double timeout_s) {
    std::uint8_t buffer[256];
    robot::UdpPeer from;
    return socket_.receive(buffer, sizeof buffer, timeout_s, from) < 0;
  }
  robot::CommandFrame exchange(const robot::SensorFrame& frame) {
    send(frame);
    const std::optional<robot::CommandFrame> c = receive();
    EXPECT_TRUE(c.has_value()) << "no reply to seq " << frame.seq;
    EXPECT_EQ(c ? c->seq : 0, frame.seq);
    return c.value_or(robot::CommandFrame{});
  }

 private:
  robot::UdpSocket socket_;
  robot::UdpPeer controller_;
};

class ControllerBinaryTest : public ::testing::Test {
 protected:
  void start(const std::vector<std::string>& extra) {
    log_ = tempPath("binary.log");
    std::vector<std::string> args = extra;
    args.insert(args.end(), {"--log", log_});
    controller_ = startController(hardwareFile(), args);
    ASSERT_NE(controller_.address.port, 0);
    robot_ = std::make_unique<Robot>(controller_.address);
  }
  // The log on stderr (no --log), and stderr on a pipe that nobody reads.
  void startLoggingTo(StderrTo stderr_to, const std::vector<std::string>& extra) {
    controller_ = startController(hardwareFile(), extra, stderr_to);
    ASSERT_NE(controller_.address.port, 0);
    robot_ = std::make_unique<Robot>(controller_.address);
  }
  // Sends `signal`; expects the SAFE frame and the end of the process, both
  // within `limit_s` of the signal. Returns the frame.
  robot::CommandFrame expectSafeFrameAndExitOn(int signal, double limit_s) {
    const auto sent = std::chrono::steady_clock::now();
    controller_.process->signal(signal);
    const std::optional<robot::CommandFrame> c = robot_->receive(2.0);
    const int code = controller_.process->wait(2.0);
    const double exited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    EXPECT_TRUE(c.has_value()) << "no safe frame on signal " << signal;
    EXPECT_EQ(code, 0);
    EXPECT_LT(exited, limit_s) << "signal " << signal;
    if (!c) return robot::CommandFrame{};
    EXPECT_EQ(c->status, robot::CommandStatus::kSafe);
    EXPECT_EQ(c->command.i1, 0.0);
    EXPECT_EQ(c->command.i2, 0.0);
    return *c;
  }
  void TearDown() override {
    if (controller_.process) controller_.process->stop();
    std::remove(log_.c_str());
  }
  // Sends stream frames [0, n) and expects fresh commands.
  void sendValid(int n) {
    for (int k = 0; k < n; ++k) {
      const robot::CommandFrame c = robot_->exchange(stream_[static_cast<std::size_t>(k)]);
      ASSERT_EQ(c.status, robot::CommandStatus::kOk) << k;
      last_ok_ = c;
    }
  }
  void expectSaturated(const robot::CommandFrame& c) {
    EXPECT_LE(std::abs(c.command.i1), 0.010);
    EXPECT_LE(std::abs(c.command.i2), 0.010);
    EXPECT_FALSE(std::isnan(c.command.i1) || std::isnan(c.command.i2));
  }
  std::string log() { return readFile(log_); }

  RunningController controller_;
  std::unique_ptr<Robot> robot_;
  std::string log_;
  robot::CommandFrame last_ok_;
  std::vector<robot::SensorFrame> stream_ = robot::test::hoppingStream(2000);
};

TEST(controller_binary, LinksNoSimulatorOptimizerOrThreadingLibrary) {
  const ProcessResult r = runProcess({"/usr/bin/ldd", HOPTUNE_CONTROLLER_BINARY});
  if (r.exit_code != 0) GTEST_SKIP() << "ldd unavailable: " << r.err;
  for (const char* heavy :
       {"SimTK", "simbody", "nlopt", "ipopt", "pagmo", "tbb", "gomp", "libomp", "boost"}) {
    EXPECT_EQ(r.out.find(heavy), std::string::npos) << heavy << " in:\n" << r.out;
  }
  EXPECT_NE(r.out.find("libyaml-cpp"), std::string::npos) << r.out;  // the small parser
}

TEST(controller_binary, LoadsAGoodFileAndRefusesBadOnes) {
  const std::string good = robot::hardwareParamsToText(robot::test::baselineHardware());
  ProcessResult r = runProcess({HOPTUNE_CONTROLLER_BINARY, "--params", hardwareFile(), "--limits",
                                robotLimitsFile(), "--check"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("schema 1, robot kenken"), std::string::npos) << r.out;
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return text;
  };
  const struct {
    const char* name;
    std::string text;
    const char* expected;
  } cases[] = {
      {"tampered", replaced("k_2: {value: 0.0605", "k_2: {value: 0.0606"), "key 'checksum'"},
      {"schema", robot::test::reseal(replaced("schema_version: 1", "schema_version: 0")),
       "stale file"},
      {"missing", robot::test::reseal(replaced("  k_d: {value: 0.00055, unit: \"A/(rad/s)\"}\n", "")),
       "key 'params.k_d' is missing"},
      {"gain", robot::test::reseal(replaced("k_2: {value: 0.0605", "k_2: {value: 0.7")),
       "field 'k_2': value 0.7 is outside the hardware range"},
  };
  for (const auto& c : cases) {
    const std::string path = tempPath(std::string("bad_") + c.name + ".yaml");
    std::ofstream(path) << c.text;
    r = runProcess({HOPTUNE_CONTROLLER_BINARY, "--params", path, "--limits", robotLimitsFile(),
                    "--listen", "127.0.0.1:0"});
    EXPECT_EQ(r.exit_code, 2) << c.name;
    EXPECT_NE(r.err.find("refusing the parameter file"), std::string::npos) << c.name << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(r.out.find("listening"), std::string::npos) << "it must not start: " << c.name;
    std::remove(path.c_str());
  }
  r = runProcess({HOPTUNE_CONTROLLER_BINARY, "--params", tempPath("absent.yaml"), "--limits",
                  robotLimitsFile(), "--check"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot open"), std::string::npos) << r.err;
  r = runProcess({HOPTUNE_CONTROLLER_BINARY, "--params", hardwareFile(), "--limits",
                  robotLimitsFile(), "--watchdog-ms", "0"});
  EXPECT_EQ(r.exit_code, 2);
}

// `text` with the value of `key` (a parameter or a limit) set to `value`.
std::string withValue(std::string text, const std::string& key, const std::string& value) {
  const std::string from = "\n  " + key + ": {value: ";
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << key;
  if (at == std::string::npos) return text;
  const std::size_t start = at + from.size();
  text.replace(start, text.find(',', start) - start, value);
  return text;
}

// Issue #18 finding 4: an exported file edited to switch the fall checks
// off, raise k_p and open the sensor ranges, its own limits section
// loosened to match and the checksum resealed, passed --check, and the loop
// answered OK to z = 0.01 m, z = 100 m and x = 1e6 m. The robot's limits
// refuse it.
TEST(controller_binary, ALoosenedResealedFileIsRefusedByTheRobotsLimits) {
  std::string text = robot::hardwareParamsToText(robot::test::baselineHardware());
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"fall_z_min", "1e-300"},
           {"fall_phi_max", "1.5"},
           {"k_p", "1"},
           {"fall_z_min_floor", "1e-300"},
           {"fall_phi_max_ceiling", "1.5"},
           {"position_gain_max", "1"},
           {"x_abs_max", "1e300"},
           {"z_min", "-1e300"},
           {"z_max", "1e300"},
           {"linear_rate_max", "1e300"}}) {
    text = withValue(text, key, value);
  }
  text = robot::test::reseal(text);  // robot::hardwareChecksum of the edited body
  // The file alone passes every check it carries: the checksum cannot tell.
  EXPECT_EQ(robot::hardwareParamsFromText(text, "loosened.yaml").params.fall_z_min, 1e-300);
  const std::string path = tempPath("loosened.yaml");
  std::ofstream(path) << text;
  ProcessResult r = runProcess(
      {HOPTUNE_CONTROLLER_BINARY, "--params", path, "--limits", robotLimitsFile(), "--check"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("refusing the parameter file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("field 'k_p': value 1 is outside the hardware range [0, 0.5] A/rad"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("loaded"), std::string::npos) << r.out;
  // The parameters left alone, only the section's sensor ranges opened.
  std::string section = robot::hardwareParamsToText(robot::test::baselineHardware());
  section = robot::test::reseal(withValue(withValue(section, "x_abs_max", "1e300"), "z_max", "1e300"));
  std::ofstream(path) << section;
  r = runProcess({HOPTUNE_CONTROLLER_BINARY, "--params", path, "--limits", robotLimitsFile(),
                  "--listen", "127.0.0.1:0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(path + ": hardware limit 'x_abs_max': value 1.0e+300 m is weaker than the "
                              "robot's 1000 m (" + robotLimitsFile()),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("listening"), std::string::npos) << r.out;
  std::remove(path.c_str());
}

TEST(controller_binary, WithoutTheRobotsLimitsFileItRefusesToStart) {
  const std::string absent = tempPath("absent_robot_limits.yaml");
  ProcessResult r = runProcess(
      {HOPTUNE_CONTROLLER_BINARY, "--params", hardwareFile(), "--limits", absent, "--check"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no robot limits file at " + absent), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--limits FILE"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("loaded"), std::string::npos) << r.out;
  // A limits file that does not read is refused as such.
  const std::string bad = tempPath("bad_robot_limits.yaml");
  std::ofstream(bad) << readFile(robotLimitsFile()) << "extra: 1\n";
  r = runProcess({HOPTUNE_CONTROLLER_BINARY, "--params", hardwareFile(), "--limits", bad,
                  "--listen", "127.0.0.1:0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("refusing the robot limits file: " + bad + ": key 'extra' is unknown"),
            std::string::npos)
      << r.err;
  std::remove(bad.c_str());
  // Without --limits: the installed default, named in --help.
  r = runProcess({HOPTUNE_CONTROLLER_BINARY, "--help"});
  const std::string marker = "(default: ";
  const std::size_t at = r.out.find(marker);
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::size_t start = at + marker.size();
  const std::string installed = r.out.substr(start, r.out.find(')', start) - start);
  if (std::ifstream(installed)) GTEST_SKIP() << installed << " is installed on this machine";
  r = runProcess({HOPTUNE_CONTROLLER_BINARY, "--params", hardwareFile(), "--check"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no robot limits file at " + installed), std::string::npos) << r.err;
}

TEST_F(ControllerBinaryTest, CurrentsAreSaturatedToTheFileLimits) {
  start({"--clock", "frame"});
  // In flight, the hip encoder ramps 0.8 rad away from the swing reference:
  // −K_1 (q1 − q̄1) reaches −0.04 A, which must leave as −i1_max.
  robot::SensorFrame f = stream_[0];
  f.reading.foot_switch = false;
  int saturated = 0;
  for (int k = 0; k < 100; ++k) {
    f.seq = static_cast<std::uint64_t>(k) + 1;
    f.reading.t = k * kPeriod;
    f.reading.q1 = -0.4 + 0.008 * k;
    const robot::CommandFrame c = robot_->exchange(f);
    ASSERT_EQ(c.status, robot::CommandStatus::kOk);
    expectSaturated(c);
    saturated += c.command.i1 == -0.010;
  }
  EXPECT_GT(saturated, 50);
}

TEST_F(ControllerBinaryTest, NanFramesAreHeldThenTheSafeStateWithinTenMilliseconds) {
  start({"--clock", "frame"});
  sendValid(100);
  const double last_valid = stream_[99].reading.t;
  bool safe = false;
  for (int k = 1; k <= 40 && !safe; ++k) {
    robot::SensorFrame f = stream_[static_cast<std::size_t>(99 + k)];
    f.reading.q2 = kNaN;
    const robot::CommandFrame c = robot_->exchange(f);
    expectSaturated(c);
    if (c.status == robot::CommandStatus::kSafe) {
      safe = true;
      EXPECT_LE(f.reading.t - last_valid, 0.010 + kPeriod + 1e-12);
      EXPECT_EQ(c.command.i1, 0.0);
      EXPECT_EQ(c.command.i2, 0.0);
    } else {
      ASSERT_EQ(c.status, robot::CommandStatus::kHeld);
      EXPECT_EQ(c.event, static_cast<std::uint8_t>(robot::SafetyEvent::kNonFinite));
      EXPECT_EQ(c.command.i1, last_ok_.command.i1);  // the last command, held
      EXPECT_EQ(c.command.i2, last_ok_.command.i2);
    }
  }
  EXPECT_TRUE(safe);
  // Latched.
  EXPECT_EQ(robot_->exchange(stream_[200]).status, robot::CommandStatus::kSafe);
  controller_.process->stop();
  const std::string text = log();
  EXPECT_NE(text.find("safety non_finite channel=q2 value=nan -> HELD"), std::string::npos) << text;
  EXPECT_NE(text.find("safety watchdog no valid frame for"), std::string::npos) << text;
}

TEST_F(ControllerBinaryTest, StaleAndOutOfOrderFramesAreHeld) {
  start({"--clock", "frame"});
  sendValid(50);
  robot::CommandFrame c = robot_->exchange(stream_[49]);  // seq 50 again
  EXPECT_EQ(c.status, robot::CommandStatus::kHeld);
  EXPECT_EQ(c.event, static_cast<std::uint8_t>(robot::SafetyEvent::kStaleSequence));
  EXPECT_EQ(c.command.i1, last_ok_.command.i1);
  c = robot_->exchange(stream_[20]);  // seq 21, long gone
  EXPECT_EQ(c.status, robot::CommandStatus::kHeld);
  EXPECT_EQ(c.event, static_cast<std::uint8_t>(robot::SafetyEvent::kOutOfOrder));
  // A frame that overtook its predecessor is taken; the predecessor is then
  // out of order.
  c = robot_->exchange(stream_[51]);
  EXPECT_EQ(c.status, robot::CommandStatus::kOk);
  EXPECT_EQ(c.event, static_cast<std::uint8_t>(robot::SafetyEvent::kSequenceGap));
  c = robot_->exchange(stream_[50]);
  EXPECT_EQ(c.status, robot::CommandStatus::kHeld);
  EXPECT_EQ(robot_->exchange(stream_[52]).status, robot::CommandStatus::kOk);
  controller_.process->stop();
  const std::string text = log();
  EXPECT_NE(text.find("safety stale_sequence"), std::string::npos) << text;
  EXPECT_NE(text.find("safety out_of_order"), std::string::npos) << text;
  EXPECT_NE(text.find("safety sequence_gap missing=1"), std::string::npos) << text;
}

TEST_F(ControllerBinaryTest, OutOfRangeFramesAreHeldThenTheSafeState) {
  start({"--clock", "frame"});
  sendValid(100);
  const double last_valid = stream_[99].reading.t;
  bool safe = false;
  for (int k = 1; k <= 40 && !safe; ++k) {
    robot::SensorFrame f = stream_[static_cast<std::size_t>(99 + k)];
    f.reading.q1 = 2.0;  // far beyond the hip stop
    const robot::CommandFrame c = robot_->exchange(f);
    expectSaturated(c);
    if (c.status == robot::CommandStatus::kSafe) {
      safe = true;
      EXPECT_LE(f.reading.t - last_valid, 0.010 + kPeriod + 1e-12);
    } else {
      EXPECT_EQ(c.event, static_cast<std::uint8_t>(robot::SafetyEvent::kOutOfRange));
    }
  }
  EXPECT_TRUE(safe);
}

// The wall-clock tests run a 100 ms watchdog: with 10 ms, a loaded 2-core
// machine sometimes keeps this process or the controller off the CPU for
// longer than that between two frames of sendValid(), and the watchdog
// trips before the test's silence begins. The 10 ms themselves are checked
// on the frame clock above and exactly in robot_loop_test.
constexpr const char* kWallClockWatchdogMs = "100";

TEST_F(ControllerBinaryTest, MissingFramesTripTheWallClockWatchdog) {
  start({"--watchdog-ms", kWallClockWatchdogMs});  // the robot's clock: receive time
  sendValid(20);
  const auto last_reply = std::chrono::steady_clock::now();
  // No more frames: the controller must command zero on its own.
  const std::optional<robot::CommandFrame> c = robot_->receive(5.0);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - last_reply).count();
  ASSERT_TRUE(c.has_value()) << "no safe command without frames";
  EXPECT_EQ(c->status, robot::CommandStatus::kSafe);
  EXPECT_EQ(c->seq, 20u);  // names the newest frame
  EXPECT_EQ(c->command.i1, 0.0);
  EXPECT_EQ(c->command.i2, 0.0);
  // The upper bound allows for a loaded machine (this is not a real-time
  // kernel); the watchdog's own timing is checked exactly in
  // robot_loop_test. Measured here from our receipt of the last reply, the
  // wait can be shorter than 100 ms when this process is scheduled late, so
  // the 100 ms are checked on the controller's own clock, in its log.
  EXPECT_GT(waited, 0.0);
  EXPECT_LT(waited, 0.5);
  EXPECT_EQ(robot_->exchange(stream_[20]).status, robot::CommandStatus::kSafe);
  controller_.process->stop();
  const std::string text = log();
  const std::string marker = "watchdog no valid frame for ";
  const std::size_t at = text.find(marker);
  ASSERT_NE(at, std::string::npos) << text;
  const double ms = std::strtod(text.c_str() + at + marker.size(), nullptr);
  EXPECT_GT(ms, 100.0) << text;
  EXPECT_LT(ms, 600.0) << text;
}

// Finding 2 of issue 18: the robot's frames stop while undecodable
// datagrams keep the controller's socket busy, so the watchdog deadline
// passes while garbage is being handled. The safe frame must still reach
// the robot (before, it never came in 2 of 5 trials).
TEST_F(ControllerBinaryTest, WatchdogTripDuringAGarbageFloodStillSendsTheSafeFrame) {
  start({"--watchdog-ms", kWallClockWatchdogMs});  // the robot's clock: receive time
  sendValid(20);
  std::atomic<bool> flooding{true};
  std::thread flood([&] {
    std::vector<std::uint8_t> garbage(robot::kSensorFrameSize, 0x5A);  // bad magic
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(400);
    while (flooding && std::chrono::steady_clock::now() < end) {
      for (int i = 0; i < 20; ++i) robot_->sendRaw(garbage);
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
  });
  // Generous: the watchdog is 100 ms; the flood lasts 400 ms.
  const std::optional<robot::CommandFrame> c = robot_->receive(1.0);
  flooding = false;
  flood.join();
  ASSERT_TRUE(c.has_value()) << "no safe frame while garbage was being handled";
  EXPECT_EQ(c->status, robot::CommandStatus::kSafe);
  EXPECT_EQ(c->seq, 20u);
  EXPECT_EQ(c->event, static_cast<std::uint8_t>(robot::SafetyEvent::kWatchdog));
  EXPECT_EQ(c->command.i1, 0.0);
  EXPECT_EQ(c->command.i2, 0.0);
}

// A stop signal sends the safe frame to the robot, then the process ends.
// The design target is 10 ms from the signal to the exit (the signal
// interrupts the wait at once; a stuck log gets 2 ms, EventLog::kStopDrain);
// the bound here is ten times that, for a loaded 2-core machine that is not
// real time.
constexpr double kStopLimit = 0.100;  // [s]

TEST_F(ControllerBinaryTest, SigtermSendsTheSafeFrameAndExitsPromptly) {
  start({"--clock", "frame"});  // no watchdog without frames: the signal is the cause
  sendValid(20);
  const robot::CommandFrame c = expectSafeFrameAndExitOn(SIGTERM, kStopLimit);
  EXPECT_EQ(c.seq, 20u);  // the newest seq, the t of the last valid frame
  EXPECT_EQ(c.t, stream_[19].reading.t);
  EXPECT_EQ(c.event, static_cast<std::uint8_t>(robot::SafetyEvent::kStopped));
  EXPECT_NE(controller_.process->output().find("state SAFE (stopped)"), std::string::npos)
      << controller_.process->output();
  EXPECT_NE(log().find("safety stopped signal=15 -> SAFE"), std::string::npos) << log();
}

TEST_F(ControllerBinaryTest, SigintSendsTheSafeFrameAndExitsPromptly) {
  start({"--clock", "frame"});
  sendValid(20);
  const robot::CommandFrame c = expectSafeFrameAndExitOn(SIGINT, kStopLimit);
  EXPECT_EQ(c.event, static_cast<std::uint8_t>(robot::SafetyEvent::kStopped));
  EXPECT_NE(log().find("safety stopped signal=2 -> SAFE"), std::string::npos) << log();
}

// Finding 3 of issue 18: the log on stderr, stderr on a pipe nobody reads.
// Before, a log line per undecodable datagram filled the pipe and the loop
// blocked in write(2): it answered no valid frame and ignored SIGTERM. Now
// repeated bad input is one line per kind per second, and the lines are
// written off the loop.
TEST_F(ControllerBinaryTest, AnUnreadLogPipeNeverStopsTheLoop) {
  ASSERT_NO_FATAL_FAILURE(startLoggingTo(StderrTo::kUnreadPipe, {"--clock", "frame"}));
  sendValid(10);
  // 3000 bad-CRC datagrams in bursts of five between valid frames (on the
  // frame clock, each counts as one 0.5 ms period; see the fuzz test below).
  const int kRounds = 600, kBurst = 5;
  for (int round = 0; round < kRounds; ++round) {
    const robot::SensorFrame& next = stream_[static_cast<std::size_t>(10 + round)];
    robot::SensorFrameBytes bad;
    robot::encodeSensorFrame(next, bad);
    bad[72] ^= 0xFF;  // the CRC
    for (int i = 0; i < kBurst; ++i) robot_->sendRaw({bad.begin(), bad.end()});
    robot_->send(next);
    // The first reply after the burst is the valid frame's: bad CRCs get none.
    const std::optional<robot::CommandFrame> reply = robot_->receive(2.0);
    ASSERT_TRUE(reply.has_value()) << "the loop stopped answering after " << round * kBurst
                                   << " bad-CRC datagrams";
    ASSERT_EQ(reply->seq, next.seq);
    ASSERT_EQ(reply->status, robot::CommandStatus::kOk) << round;
  }
  int answered = 0;
  for (int k = 0; k < 200; ++k) {
    robot_->send(stream_[static_cast<std::size_t>(10 + kRounds + k)]);
    const std::optional<robot::CommandFrame> c = robot_->receive(2.0);
    answered += c.has_value() && c->status == robot::CommandStatus::kOk;
  }
  EXPECT_EQ(answered, 200);
  expectSafeFrameAndExitOn(SIGTERM, kStopLimit);
  const std::string out = controller_.process->output();
  EXPECT_NE(out.find(std::to_string(kRounds * kBurst) + " undecodable"), std::string::npos) << out;
  EXPECT_NE(out.find(" suppressed"), std::string::npos) << out;
  EXPECT_NE(out.find("heap allocations in the loop: 0"), std::string::npos) << out;
}

// The log's reader stalled long ago: its pipe is full before the start. The
// controller starts, answers, stops on SIGTERM with the safe frame, and
// reports the lines it could not write.
TEST_F(ControllerBinaryTest, AFullLogPipeNeitherStopsTheLoopNorDelaysTheStop) {
  ASSERT_NO_FATAL_FAILURE(startLoggingTo(StderrTo::kFullPipe, {"--clock", "frame"}));
  sendValid(1000);  // FSM transitions to log
  robot::SensorFrame nan_frame = stream_[1000];
  nan_frame.reading.q2 = kNaN;
  EXPECT_EQ(robot_->exchange(nan_frame).status, robot::CommandStatus::kHeld);
  expectSafeFrameAndExitOn(SIGTERM, kStopLimit);
  const std::string out = controller_.process->output();
  EXPECT_NE(out.find("log lines: 0 written"), std::string::npos) << out;
  EXPECT_EQ(out.find(" 0 dropped"), std::string::npos) << out;
  EXPECT_NE(out.find("heap allocations in the loop: 0"), std::string::npos) << out;
}

// The log's reader went away: a write fails (EPIPE) instead of killing the
// controller with SIGPIPE.
TEST_F(ControllerBinaryTest, AClosedLogPipeDoesNotKillTheLoop) {
  ASSERT_NO_FATAL_FAILURE(startLoggingTo(StderrTo::kClosedPipe, {"--clock", "frame"}));
  sendValid(1000);
  expectSafeFrameAndExitOn(SIGTERM, kStopLimit);
  EXPECT_EQ(controller_.process->output().find(" 0 dropped"), std::string::npos)
      << controller_.process->output();
}

TEST_F(ControllerBinaryTest, MissingFramesByTheirTimeStampsTripTheWatchdog) {
  start({"--clock", "frame"});
  sendValid(100);
  const robot::CommandFrame c = robot_->exchange(stream_[99 + 21]);  // 10.5 ms later
  EXPECT_EQ(c.status, robot::CommandStatus::kSafe);
  EXPECT_EQ(c.command.i1, 0.0);
}

// Finding 5 of issue 18: the robot's address is latched from its first
// valid frame. Before, the newest sender was "the robot": one replayed
// frame from another port got an answer, and the watchdog's safe frame then
// went to that port; the robot's got none.
TEST_F(ControllerBinaryTest, AReplayedFrameFromAnotherPortIsIgnoredAndTheSafeFrameGoesToTheRobot) {
  start({"--watchdog-ms", kWallClockWatchdogMs});
  sendValid(20);
  Robot stranger(controller_.address);
  stranger.send(stream_[20]);  // a replay of the robot's next frame
  const std::optional<robot::CommandFrame> safe = robot_->receive(2.0);
  ASSERT_TRUE(safe.has_value()) << "the robot got no safe frame";
  EXPECT_EQ(safe->status, robot::CommandStatus::kSafe);
  EXPECT_EQ(safe->seq, 20u);  // the stranger's seq 21 changed nothing
  EXPECT_EQ(safe->event, static_cast<std::uint8_t>(robot::SafetyEvent::kWatchdog));
  EXPECT_TRUE(stranger.silent(0.1)) << "the stranger got an answer";
  ASSERT_EQ(controller_.process->stop(), 0);
  const std::string out = controller_.process->output();
  EXPECT_NE(out.find("20 frames: 20 ok"), std::string::npos) << out;
  EXPECT_NE(out.find("1 from strangers"), std::string::npos) << out;
  EXPECT_NE(log().find("safety stranger from 127.0.0.1:" + std::to_string(stranger.address().port) +
                       " (76 bytes ignored)"),
            std::string::npos)
      << log();
}

// A stranger's datagrams keep the socket busy after the robot's frames
// stopped: the watchdog still trips, and its safe frame goes to the robot.
TEST_F(ControllerBinaryTest, WatchdogTripDuringAStrangersFloodSendsTheSafeFrameToTheRobot) {
  start({"--watchdog-ms", kWallClockWatchdogMs});
  sendValid(20);
  Robot stranger(controller_.address);
  std::atomic<bool> flooding{true};
  std::thread flood([&] {
    robot::SensorFrameBytes bytes;
    std::uint64_t k = 20;
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(600);
    while (flooding && std::chrono::steady_clock::now() < end) {
      for (int i = 0; i < 20; ++i) {
        robot::encodeSensorFrame(stream_[k++ % stream_.size()], bytes);
        stranger.sendRaw({bytes.begin(), bytes.end()});
      }
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
  });
  const std::optional<robot::CommandFrame> c = robot_->receive(2.0);
  flooding = false;
  flood.join();
  ASSERT_TRUE(c.has_value()) << "no safe frame for the robot";
  EXPECT_EQ(c->status, robot::CommandStatus::kSafe);
  EXPECT_EQ(c->seq, 20u);
  EXPECT_TRUE(stranger.silent(0.1)) << "the stranger got an answer";
}

// With --robot HOST:PORT the robot is known from the start: a stranger that
// speaks first gets nothing and changes nothing, and the stop's safe frame
// goes to the robot even before its first frame.
TEST_F(ControllerBinaryTest, AGivenRobotIsTheOnlyPeerFromTheStart) {
  robot::UdpSocket robot_socket({0x7F000001u, 0});
  const robot::UdpPeer robot_address = robot_socket.local();
  log_ = tempPath("binary.log");
  controller_ = startController(
      hardwareFile(),
      {"--clock", "frame", "--robot", "127.0.0.1:" + std::to_string(robot_address.port), "--log",
       log_});
  ASSERT_NE(controller_.address.port, 0);
  robot_ = std::make_unique<Robot>(std::move(robot_socket), controller_.address);
  Robot stranger(controller_.address);
  stranger.send(stream_[0]);  // the robot's first frame, from a stranger, first
  EXPECT_TRUE(stranger.silent(0.1));
  sendValid(10);  // seq 1 is not stale: the stranger's seq 1 changed nothing
  const robot::CommandFrame c = expectSafeFrameAndExitOn(SIGTERM, kStopLimit);
  EXPECT_EQ(c.seq, 10u);
  EXPECT_TRUE(stranger.silent(0.05));
  EXPECT_NE(controller_.process->output().find("1 from strangers"), std::string::npos)
      << controller_.process->output();
}

TEST_F(ControllerBinaryTest, AGivenRobotIsToldOfTheStopBeforeItsFirstFrame) {
  robot::UdpSocket robot_socket({0x7F000001u, 0});
  const robot::UdpPeer robot_address = robot_socket.local();
  controller_ = startController(
      hardwareFile(), {"--robot", "127.0.0.1:" + std::to_string(robot_address.port)});
  ASSERT_NE(controller_.address.port, 0);
  robot_ = std::make_unique<Robot>(std::move(robot_socket), controller_.address);
  const robot::CommandFrame c = expectSafeFrameAndExitOn(SIGTERM, kStopLimit);
  EXPECT_EQ(c.seq, 0u);
  const ProcessResult bad =
      runProcess({HOPTUNE_CONTROLLER_BINARY, "--params", hardwareFile(), "--limits",
                  robotLimitsFile(), "--listen", "127.0.0.1:0", "--robot", "127.0.0.1"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("expected HOST:PORT"), std::string::npos) << bad.err;
}

// One forged frame from the robot's own address with seq 2^64 - 1: before,
// every later frame was out of order (held, then the watchdog: one packet
// took the robot down). A seq that far ahead is refused as implausible and
// does not move the newest seq.
TEST_F(ControllerBinaryTest, AForgedFarFutureSeqDoesNotLockOutTheRobot) {
  start({"--clock", "frame"});
  sendValid(50);
  robot::SensorFrame forged = stream_[50];
  forged.seq = std::numeric_limits<std::uint64_t>::max();
  const robot::CommandFrame c = robot_->exchange(forged);
  EXPECT_EQ(c.status, robot::CommandStatus::kHeld);
  EXPECT_EQ(c.event, static_cast<std::uint8_t>(robot::SafetyEvent::kSequenceJump));
  EXPECT_EQ(c.command.i1, last_ok_.command.i1);
  for (int k = 50; k < 100; ++k) {
    ASSERT_EQ(robot_->exchange(stream_[static_cast<std::size_t>(k)]).status,
              robot::CommandStatus::kOk)
        << k;
  }
  controller_.process->stop();
  EXPECT_NE(log().find("safety sequence_jump"), std::string::npos) << log();
}

// Seeded fuzz through the socket: undecodable datagrams get no reply, are
// logged, and the loop carries on with the next valid frame. Garbage comes
// in bursts of five between valid frames: on the frame clock every datagram
// counts as one 0.5 ms period, so twenty in a row would (rightly) trip the
// watchdog.
TEST_F(ControllerBinaryTest, UndecodableDatagramsAreDroppedAndTheLoopGoesOn) {
  start({"--clock", "frame"});
  sendValid(10);
  std::mt19937_64 rng(20240608);  // fixed seed
  const int kRounds = 60, kBurst = 5;
  for (int round = 0; round < kRounds; ++round) {
    const robot::SensorFrame& next = stream_[static_cast<std::size_t>(10 + round)];
    robot::SensorFrameBytes valid;
    robot::encodeSensorFrame(next, valid);
    for (int i = 0; i < kBurst; ++i) {
      std::vector<std::uint8_t> bytes;
      if (i % 2 == 0) {
        bytes.resize(rng() % 200);
        for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
      } else {
        bytes.assign(valid.begin(), valid.end());  // a valid frame, one byte corrupted
        bytes[rng() % bytes.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
      }
      robot_->sendRaw(bytes);
    }
    // The first reply after the garbage is the one for the valid frame.
    const robot::CommandFrame c = robot_->exchange(next);
    ASSERT_EQ(c.status, robot::CommandStatus::kOk) << round;
  }
  EXPECT_FALSE(robot_->receive(0.05).has_value());  // nothing else came back
  ASSERT_EQ(controller_.process->stop(), 0);
  const std::string out = controller_.process->output();
  EXPECT_NE(
      out.find(std::to_string(10 + kRounds) + " frames: " + std::to_string(10 + kRounds) + " ok"),
      std::string::npos)
      << out;
  EXPECT_NE(out.find(std::to_string(kRounds * kBurst) + " undecodable"), std::string::npos) << out;
  EXPECT_NE(out.find("heap allocations in the loop: 0"), std::string::npos) << out;
  EXPECT_NE(log().find("safety decode_error"), std::string::npos);
}

}  // namespace
}  // namespace hoptune::apps::test
