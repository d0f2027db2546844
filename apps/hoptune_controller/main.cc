// hoptune-controller: the lean robot-side program. It loads the robot's own
// limits file (src/robot/robot_limits.h) and a hardware parameter file
// (src/robot/hardware_params.h) checked against it, and runs the 2 kHz loop of
// src/robot/robot_loop.h over the UDP frame protocol
// (docs/robot_protocol.md), replays a recorded sensor stream, or benchmarks
// the loop. It links hoptune_robot only.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "robot/event_log.h"
#include "robot/frame_protocol.h"
#include "robot/hardware_params.h"
#include "robot/robot_limits.h"
#include "robot/robot_link.h"
#include "robot/robot_loop.h"
#include "robot/stream_log.h"
#include "robot/udp_link.h"
#include "hoptune_controller/allocation_counter.h"

namespace hoptune::app {
namespace {

namespace common = hoptune::common;
namespace ctl = hoptune::controller;
namespace robot = hoptune::robot;

// The robot limits file read when --limits is not given: where
// cmake/HoptuneInstall.cmake installs it (HOPTUNE_ROBOT_LIMITS_FILE).
constexpr const char* kDefaultLimits = HOPTUNE_ROBOT_LIMITS_FILE;

constexpr const char* kUsage =
    "usage:\n"
    "  hoptune-controller --params HWFILE [--limits FILE] [--check]\n"
    "  hoptune-controller --params HWFILE [--limits FILE] --listen HOST:PORT\n"
    "                     [--robot HOST:PORT] [--watchdog-ms 10] [--clock wall|frame]\n"
    "                     [--log FILE]\n"
    "  hoptune-controller --params HWFILE [--limits FILE] --replay SENSORLOG\n"
    "                     --out COMMANDS [--watchdog-ms 10] [--log FILE]\n"
    "  hoptune-controller --params HWFILE [--limits FILE] --bench N [--replay SENSORLOG]\n"
    "\n"
    "  --params HWFILE   hardware parameter file written by `hoptune export`\n"
    "  --limits FILE     the robot's own limits file (`hoptune export --robot-limits`):\n"
    "                    the parameters must pass it and the file's limits section may\n"
    "                    be stricter, never weaker (default: " HOPTUNE_ROBOT_LIMITS_FILE ")\n"
    "  --check           load and check the file, print it, exit\n"
    "  --listen H:P      serve the frame protocol on UDP H:P (port 0: any free port;\n"
    "                    the port is printed on stdout)\n"
    "  --robot H:P       the robot's address: datagrams from any other are ignored\n"
    "                    (default: the sender of the first valid frame, latched)\n"
    "  --watchdog-ms MS  safe state after MS ms without a valid frame (default 10)\n"
    "  --clock wall      watchdog on the receive time (default; the robot)\n"
    "  --clock frame     watchdog on the frames' time stamps (a simulator that is not\n"
    "                    real time, hardware in the loop)\n"
    "  --log FILE        FSM transitions and safety events (default: stderr)\n"
    "  --replay LOG      feed a recorded sensor log (frame clock) ...\n"
    "  --out FILE        ... and write the commands it would have sent\n"
    "  --bench N         time N loop passes on the --replay stream or a synthetic one\n";

struct Options {
  std::string params;
  std::string limits = kDefaultLimits;
  bool check = false;
  std::string listen;
  std::string robot;        ///< --robot as given, empty: latched
  robot::UdpPeer robot_at;  ///< --robot resolved
  double watchdog_ms = 10.0;
  std::string clock = "wall";
  std::string log;
  std::string replay;
  std::string out;
  long bench = 0;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Options parseOptions(int argc, char** argv) {
  Options o;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) throw UsageError(std::string(argv[i]) + " needs a value");
    return argv[++i];
  };
  auto number = [](const std::string& flag, const std::string& text) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
      throw UsageError(flag + ": '" + text + "' is not a number");
    }
    return v;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--params") {
      o.params = value(i);
    } else if (arg == "--limits") {
      o.limits = value(i);
    } else if (arg == "--check") {
      o.check = true;
    } else if (arg == "--listen") {
      o.listen = value(i);
    } else if (arg == "--robot") {
      o.robot = value(i);
      try {
        o.robot_at = robot::parseEndpoint(o.robot);
      } catch (const robot::UdpError& e) {
        throw UsageError(std::string("--robot: ") + e.what());
      }
    } else if (arg == "--watchdog-ms") {
      o.watchdog_ms = number(arg, value(i));
      if (!(o.watchdog_ms >= 1.0 && o.watchdog_ms <= 1000.0)) {
        throw UsageError("--watchdog-ms: " + std::to_string(o.watchdog_ms) +
                         " is outside [1, 1000] ms");
      }
    } else if (arg == "--clock") {
      o.clock = value(i);
      if (o.clock != "wall" && o.clock != "frame") {
        throw UsageError("--clock: '" + o.clock + "', expected wall or frame");
      }
    } else if (arg == "--log") {
      o.log = value(i);
    } else if (arg == "--replay") {
      o.replay = value(i);
    } else if (arg == "--out") {
      o.out = value(i);
    } else if (arg == "--bench") {
      const double n = number(arg, value(i));
      if (!(n >= 1 && n <= 1e7) || n != std::floor(n)) {
        throw UsageError("--bench: expected a whole number of steps in [1, 1e7]");
      }
      o.bench = static_cast<long>(n);
    } else if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else {
      throw UsageError("unknown option '" + arg + "'");
    }
  }
  if (o.params.empty()) throw UsageError("--params HWFILE is required");
  const int modes = (o.check ? 1 : 0) + (!o.listen.empty() ? 1 : 0) + (o.bench > 0 ? 1 : 0) +
                    (!o.replay.empty() && o.bench == 0 ? 1 : 0);
  if (modes > 1) throw UsageError("give one of --check, --listen, --replay, --bench");
  if (!o.robot.empty() && o.listen.empty()) throw UsageError("--robot needs --listen");
  if (!o.replay.empty() && o.bench == 0 && o.out.empty()) {
    throw UsageError("--replay needs --out COMMANDS");
  }
  return o;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The stop signal that came (SIGINT, SIGTERM), 0 while none.
volatile sig_atomic_t g_stop = 0;
void onSignal(int signal) { g_stop = signal; }

// SIGINT and SIGTERM set g_stop. They stay blocked in this thread except
// while it waits for a datagram: the returned mask, for the wait (ppoll),
// unblocks them. So a stop signal ends the wait at once, also one that came
// while a frame was handled (it waits, pending, for the next wait), and
// never interrupts anything else. The logger thread blocks every signal
// (event_log.h), so no signal goes astray there.
sigset_t installStopSignals() {
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: ppoll returns EINTR
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
  sigset_t stop, wait_mask;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  ::pthread_sigmask(SIG_BLOCK, &stop, &wait_mask);
  sigdelset(&wait_mask, SIGINT);
  sigdelset(&wait_mask, SIGTERM);
  return wait_mask;
}

void printStats(const char* mode, const robot::LoopState& s, std::uint64_t strangers,
                const robot::LogStats& log, std::uint64_t allocations) {
  std::printf("hoptune-controller: %s: %" PRIu64 " frames: %" PRIu64 " ok, %" PRIu64
              " held, %" PRIu64 " safe; %" PRIu64 " undecodable, %" PRIu64
              " from strangers, %" PRIu64 " missing; state %s%s%s; log lines: %" PRIu64
              " written, %" PRIu64 " suppressed, %" PRIu64
              " dropped; heap allocations in the loop: %" PRIu64 "\n",
              mode, s.safety.frames, s.replies_ok, s.replies_held, s.replies_safe, s.decode_errors,
              strangers, s.safety.missing, s.safety.safe ? "SAFE (" : "running",
              s.safety.safe ? robot::toString(s.safety.safe_reason) : "", s.safety.safe ? ")" : "",
              log.written, log.suppressed, log.dropped, allocations);
  std::fflush(stdout);
}

// The longest wait for a datagram [s]; nothing needs the loop sooner when
// the watchdog is not armed (a stop signal ends the wait at once).
constexpr double kMaxWait = 0.1;

int runListen(const Options& o, const robot::LoopConfig& config, robot::EventLog& log) {
  robot::UdpSocket socket(robot::parseEndpoint(o.listen));
  const sigset_t wait_mask = installStopSignals();
  std::printf("hoptune-controller: listening on %s (watchdog %g ms, clock %s, robot %s)\n",
              robot::toString(socket.local()).c_str(), o.watchdog_ms, o.clock.c_str(),
              o.robot.empty() ? "the sender of the first valid frame"
                              : robot::toString(o.robot_at).c_str());
  std::fflush(stdout);

  robot::RobotPeer robot = o.robot.empty() ? robot::RobotPeer{} : robot::givenRobot(o.robot_at);
  robot::LoopState state = robot::initialLoopState(config);
  robot::LoopEvents events;
  robot::CommandFrame reply;
  robot::CommandFrameBytes reply_bytes;
  std::uint8_t buffer[2 * robot::kSensorFrameSize];
  robot::UdpPeer from;
  auto send = [&](const robot::Outgoing& out) {
    if (!out.send) return;
    robot::encodeCommandFrame(reply, reply_bytes);
    socket.send(reply_bytes.data(), reply_bytes.size(), out.to);
  };
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t allocations_before = allocationCount();
  while (g_stop == 0) {
    // Wake at the watchdog deadline.
    const double deadline = robot::watchdogDeadline(config.safety, state.safety);
    const double timeout = config.frame_clock || std::isinf(deadline)
                               ? kMaxWait
                               : std::clamp(deadline - secondsSince(start), 0.0, kMaxWait);
    const long n = socket.receive(buffer, sizeof buffer, timeout, from, &wait_mask);
    if (n == robot::UdpSocket::kInterrupted) continue;
    const double now = secondsSince(start);
    events.size = 0;
    // Every command frame goes to the robot (robot_link.h); strangers are
    // ignored.
    send(n == robot::UdpSocket::kTimeout
             ? robot::serveIdle(now, config, state, robot, reply, events)
             : robot::serveDatagram(buffer, static_cast<std::size_t>(n), from, now, config, state,
                                    robot, reply, events));
    log.post(events);
  }
  // Stopped by a signal: the safe state, and the robot is told before the
  // program ends (then its amplifiers do not hold the last current).
  const double now = secondsSince(start);
  events.size = 0;
  send(robot::serveStop(now, g_stop, config, state, robot, reply, events));
  log.post(events);
  const robot::LogStats log_stats = log.stop(config.frame_clock ? state.clock : now);
  printStats("stopped", state, robot.strangers, log_stats, allocationCount() - allocations_before);
  return 0;
}

std::vector<robot::SensorFrame> framesOf(const std::vector<robot::SensorLogRow>& rows) {
  std::vector<robot::SensorFrame> frames;
  frames.reserve(rows.size());
  for (const robot::SensorLogRow& row : rows)
    frames.push_back(robot::SensorFrame{row.seq, row.reading});
  return frames;
}

int runReplay(const Options& o, const robot::LoopConfig& config, robot::EventLog& log) {
  const std::vector<robot::SensorFrame> frames = framesOf(robot::readSensorLog(o.replay));
  std::vector<robot::CommandFrame> commands;
  commands.reserve(frames.size());
  robot::LoopState state = robot::initialLoopState(config);
  robot::LoopEvents events;
  const std::uint64_t allocations_before = allocationCount();
  for (const robot::SensorFrame& frame : frames) {
    events.size = 0;
    commands.push_back(robot::handleFrame(frame, 0.0, config, state, events));
    log.post(events);
  }
  const std::uint64_t allocations = allocationCount() - allocations_before;
  const robot::LogStats log_stats = log.stop(state.clock);
  common::writeFileAtomic(o.out, robot::commandLogCsv(commands));
  printStats("replayed", state, 0, log_stats, allocations);
  std::printf("hoptune-controller: wrote %s (%zu commands)\n", o.out.c_str(), commands.size());
  return 0;
}

// A hopping-like stream for the benchmark when no recording is given: 2 Hz
// hops, the foot switch closed for 0.15 s of each 0.5 s.
std::vector<robot::SensorFrame> syntheticFrames(double period) {
  constexpr double kTwoPi = 6.283185307179586;
  std::vector<robot::SensorFrame> frames;
  const int count = static_cast<int>(std::lround(1.0 / period));
  for (int k = 0; k < count; ++k) {
    const double t = k * period;
    const double phase = std::fmod(t, 0.5);
    robot::SensorFrame f;
    f.seq = static_cast<std::uint64_t>(k) + 1;
    f.reading.t = t;
    f.reading.x = 1.0 * t;
    f.reading.z = 0.5 + 0.08 * std::sin(kTwoPi * 2.0 * t);
    f.reading.phi = 0.1 * std::sin(kTwoPi * 2.0 * t);
    f.reading.q1 = -0.4 + 0.3 * std::sin(kTwoPi * 2.0 * t);
    f.reading.q2 = -1.0 + 0.3 * std::sin(kTwoPi * 2.0 * t + 1.0);
    f.reading.q3 = f.reading.q2 + 0.05 * std::sin(kTwoPi * 4.0 * t);
    f.reading.foot_switch = phase >= 0.3 && phase < 0.45;
    frames.push_back(f);
  }
  return frames;
}

double percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  const std::size_t rank = static_cast<std::size_t>(std::ceil(p * values.size()));
  return values[std::min(values.size() - 1, rank == 0 ? 0 : rank - 1)];
}

int runBench(const Options& o, const robot::LoopConfig& config) {
  const std::vector<robot::SensorFrame> frames = o.replay.empty()
                                                   ? syntheticFrames(config.params.sample_period)
                                                   : framesOf(robot::readSensorLog(o.replay));
  if (frames.empty()) throw std::runtime_error("bench: the stream is empty");
  std::vector<robot::SensorFrameBytes> datagrams(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) robot::encodeSensorFrame(frames[i], datagrams[i]);

  using Clock = std::chrono::steady_clock;
  const std::size_t n = static_cast<std::size_t>(o.bench);
  std::vector<double> loop_us(n), step_us(n);
  robot::LoopState state;
  robot::LoopEvents events;
  robot::CommandFrame reply;
  robot::CommandFrameBytes reply_bytes;
  std::uint64_t ok = 0;
  const std::uint64_t allocations_before = allocationCount();
  // One loop pass: decode, safety monitor, FSM step, saturation, encode. The
  // stream restarts from a fresh state at each pass over it.
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = k % frames.size();
    if (i == 0) state = robot::initialLoopState(config);
    events.size = 0;
    const auto t0 = Clock::now();
    robot::handleDatagram(datagrams[i].data(), datagrams[i].size(), 0.0, config, state, reply,
                        events);
    robot::encodeCommandFrame(reply, reply_bytes);
    const auto t1 = Clock::now();
    loop_us[k] = std::chrono::duration<double, std::micro>(t1 - t0).count();
    ok += reply.status == robot::CommandStatus::kOk;
  }
  // controller::step() alone on the same readings.
  ctl::FsmState fsm;
  double sink = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = k % frames.size();
    if (i == 0) fsm = ctl::initialState(config.params);
    const auto t0 = Clock::now();
    const ctl::CurrentCommand c = ctl::step(frames[i].reading, config.params, fsm);
    const auto t1 = Clock::now();
    sink += c.i1;
    step_us[k] = std::chrono::duration<double, std::micro>(t1 - t0).count();
  }
  const std::uint64_t allocations = allocationCount() - allocations_before;
  std::printf(
      "hoptune-controller: bench: %zu steps over a %s stream of %zu frames, %.1f %% "
      "answered ok\n",
      n, o.replay.empty() ? "synthetic" : "recorded", frames.size(),
      100.0 * static_cast<double>(ok) / static_cast<double>(n));
  std::printf(
      "bench: loop pass (decode + safety + FSM step + encode): median %.3f us, p99 "
      "%.3f us, max %.3f us\n",
      percentile(loop_us, 0.5), percentile(loop_us, 0.99), percentile(loop_us, 1.0));
  std::printf(
      "bench: controller::step alone:                         median %.3f us, p99 "
      "%.3f us, max %.3f us\n",
      percentile(step_us, 0.5), percentile(step_us, 0.99), percentile(step_us, 1.0));
  std::printf("bench: heap allocations in the timed loops: %" PRIu64 " (checksum %g)\n",
              allocations, sink);
  return 0;
}

int run(int argc, char** argv) {
  Options o;
  try {
    o = parseOptions(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "hoptune-controller: %s\n\n%s", e.what(), kUsage);
    return 2;
  }
  robot::HardwareLimits robot_limits;
  try {
    robot_limits = robot::readRobotLimits(o.limits);
  } catch (const ctl::ParamError& e) {
    if (::access(o.limits.c_str(), F_OK) != 0) {
      std::fprintf(stderr,
                   "hoptune-controller: no robot limits file at %s: refusing to start; install "
                   "the robot's limits there (config/kenken_robot_limits.yaml for Kenken) or give "
                   "--limits FILE (%s)\n",
                   o.limits.c_str(), e.what());
    } else {
      std::fprintf(stderr, "hoptune-controller: refusing the robot limits file: %s\n", e.what());
    }
    return 2;
  }
  robot::HardwareParams hw;
  try {
    hw = robot::readHardwareParams(o.params);
    // The loop saturates and checks with the stricter of the file's limits
    // and the robot's, field by field (robot_limits.h).
    hw.limits = robot::limitsOnRobot(hw, o.params, robot_limits, o.limits);
  } catch (const ctl::ParamError& e) {
    std::fprintf(stderr, "hoptune-controller: refusing the parameter file: %s\n", e.what());
    return 2;
  }
  const robot::LoopConfig config =
      robot::loopConfig(hw, o.watchdog_ms / 1000.0, o.clock == "frame" || !o.replay.empty());
  std::printf(
      "hoptune-controller: loaded %s: schema %d, robot %s, model %s (hash %s), source %s, "
      "revision %s; i1_max %g A, i2_max %g A, xdot_d %g m/s; robot limits %s\n",
      o.params.c_str(), hw.schema_version, hw.robot_model.c_str(), hw.model_file.c_str(),
      hw.model_hash.c_str(), hw.source_study.c_str(), hw.git_revision.c_str(), hw.params.i1_max,
      hw.params.i2_max, hw.params.xdot_d, o.limits.c_str());
  std::fflush(stdout);
  if (o.check) return 0;
  try {
    if (o.bench > 0) return runBench(o, config);
    char header[512];
    std::snprintf(header, sizeof header,
                  "# hoptune-controller log: params %s (checksum-verified), robot limits %s, "
                  "watchdog %g ms, clock %s",
                  o.params.c_str(), o.limits.c_str(), o.watchdog_ms,
                  config.frame_clock ? "frame" : "wall");
    // The robot's loop drops what its log cannot take; a replay is offline
    // and waits for its log.
    robot::EventLog log(o.log, header,
                        o.replay.empty() ? robot::LogOverflow::kDrop : robot::LogOverflow::kWait);
    if (!o.replay.empty()) return runReplay(o, config, log);
    if (!o.listen.empty()) return runListen(o, config, log);
    std::fprintf(stderr,
                 "hoptune-controller: nothing to do (give --listen, --replay or --bench)\n");
    return 2;
  } catch (const robot::StreamLogError& e) {
    std::fprintf(stderr, "hoptune-controller: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hoptune-controller: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace
}  // namespace hoptune::app

int main(int argc, char** argv) { return hoptune::app::run(argc, argv); }
