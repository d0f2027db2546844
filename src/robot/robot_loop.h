#pragma once
/// @file
/// One pass of the robot's 2 kHz control loop, without the I/O: a sensor
/// datagram in, a command frame out, and the log events of that pass.
///
///   datagram ─decode─▶ SensorFrame ─safety monitor─▶ controller::step()
///            ─saturate─▶ CommandFrame (echoing seq and t)
///
///  - A datagram that does not decode (size, magic, version, CRC, flags) is
///    dropped without a reply: its seq cannot be trusted. It is logged. The
///    watchdog still runs on it, and when it trips there the pass gives the
///    safe command, which goes to the robot (not to the datagram's sender).
///  - A refused frame (safety_monitor.h) gets status HELD and the last
///    command, which is already saturated; the FSM does not see the frame.
///  - In the safe state every frame gets status SAFE and zero currents. The
///    safe state is entered by the watchdog, when the FSM enters FALLEN, or
///    when a stop signal ends the loop (handleStop()).
///  - A valid frame runs controller::step() with the file's parameters; the
///    command is saturated again to ±i1_max, ±i2_max (step() already does
///    it; the second clamp also maps a non-finite current to zero) and sent
///    with status OK.
///
/// The same function runs the UDP loop of `hoptune-controller`, its replay
/// and its benchmark, so what is replayed is what would have been sent.
/// Everything is in plain structs owned by the caller, and nothing is
/// allocated: events go into a fixed-capacity LoopEvents, and formatEvent()
/// writes into a caller's buffer.

#include <array>
#include <cstddef>
#include <cstdint>

#include "controller/fsm_controller.h"
#include "robot/frame_protocol.h"
#include "robot/hardware_params.h"
#include "robot/safety_monitor.h"

namespace hoptune::robot {

/// The constant inputs of the loop.
struct LoopConfig {
  controller::FsmParams params;
  HardwareLimits limits;
  SafetyConfig safety;
  /// false: the monitor's clock is the `now` the caller passes (the receive
  /// time on a monotonic clock, on the robot). true: the *frame clock*, for
  /// a stream fed at its own pace (a replay, or a simulator that is not real
  /// time): each datagram advances the clock to its time stamp when that is
  /// finite and later, otherwise by one loop_period, since on the robot a
  /// frame arrives only once per period. The passed `now` is then ignored
  /// and handleIdle() never trips: without frames, no time passes.
  bool frame_clock = false;
};

/// The loop configuration of a loaded hardware file, with the watchdog time
/// [s].
LoopConfig loopConfig(const HardwareParams& hardware, double watchdog, bool frame_clock = false);

/// Everything the loop remembers between frames.
struct LoopState {
  controller::FsmState fsm;
  SafetyState safety;
  controller::CurrentCommand last_command;  ///< Last command sent with status OK.
  std::uint64_t replies_ok = 0, replies_held = 0, replies_safe = 0;
  std::uint64_t decode_errors = 0;
  std::uint64_t events_dropped = 0;  ///< Events beyond LoopEvents capacity.
  bool clock_started = false;        ///< Frame clock: a datagram has been seen.
  double clock = 0.0;                ///< Frame clock: its current time [s].
};

/// State before the first frame: the FSM starts in SWING, as the simulated
/// drop does (fsm_controller.h initialState()).
LoopState initialLoopState(const LoopConfig& config);

/// One line of the loop's log.
struct LoopEvent {
  /// kSuppressed: the closing count of a rate-limited kind (log_rate_limit.h);
  /// kRobotLatched: the robot's address became known (robot_link.h).
  enum class Kind : std::uint8_t { kFsmTransition, kSafety, kSuppressed, kRobotLatched };
  Kind kind = Kind::kSafety;
  double now = 0.0;       ///< Monitor clock [s].
  std::uint64_t seq = 0;  ///< seq of the frame, 0 if none.
  double t = 0.0;         ///< Time stamp of the frame [s].
  // FSM_TRANSITION
  controller::Event fsm_event = controller::Event::kNone;
  controller::Phase from = controller::Phase::kSwing, to = controller::Phase::kSwing;
  // SAFETY
  SafetyEvent safety = SafetyEvent::kNone;
  SensorChannel channel = SensorChannel::kNone;
  double value = 0.0;       ///< Offending value, or ms without a valid frame.
  /// Frames missing (SEQUENCE_GAP), bytes (DECODE_ERROR), the signal (STOPPED).
  std::uint64_t count = 0;
  DecodeError decode = DecodeError::kNone;
  controller::FallReason fall = controller::FallReason::kNone;
  /// Events of this kind held back by the log's rate limit before this one
  /// (SUPPRESSED: since the last line of kind `safety`).
  std::uint64_t suppressed = 0;
  /// The sender (STRANGER) or the robot (ROBOT_LATCHED): IPv4 address and
  /// port in host byte order.
  std::uint32_t peer_address = 0;
  std::uint16_t peer_port = 0;
};

/// The events of one pass; at most four can occur (watchdog, refusal, gap;
/// or gap, transition, fall).
struct LoopEvents {
  static constexpr std::size_t kCapacity = 4;
  std::array<LoopEvent, kCapacity> items;
  std::size_t size = 0;
};

/// Adds `event` to `events`, or counts it in state.events_dropped when
/// they are full.
void pushEvent(LoopEvents& events, LoopState& state, const LoopEvent& event);

/// One received datagram at monitor time `now`. Returns true when `reply`
/// holds a command to send: every decoded frame gets one (its answer), and
/// a datagram that does not decode gets one only when the watchdog tripped
/// on it (the SAFE command of handleIdle(), for the robot).
bool handleDatagram(const std::uint8_t* data, std::size_t size, double now,
                    const LoopConfig& config, LoopState& state, CommandFrame& reply,
                    LoopEvents& events);

/// One decoded frame (replay, benchmark, tests). Always gives a reply.
CommandFrame handleFrame(const SensorFrame& frame, double now, const LoopConfig& config,
                         LoopState& state, LoopEvents& events);

/// Between frames: runs the watchdog. Returns true when it tripped at `now`;
/// `reply` then holds the SAFE command (the newest seq, the t of the last
/// valid frame) to send unsolicited to the robot.
bool handleIdle(double now, const LoopConfig& config, LoopState& state, CommandFrame& reply,
                LoopEvents& events);

/// The loop ends on stop signal `signal` (SIGTERM, SIGINT) at `now`: the
/// safe state (reason STOPPED, unless it is safe already) and the SAFE
/// command (the newest seq, the t of the last valid frame) for the robot,
/// so that its amplifiers do not hold the last current after the
/// controller is gone. The command is not counted in replies_safe.
CommandFrame handleStop(double now, int signal, const LoopConfig& config, LoopState& state,
                        LoopEvents& events);

/// One log line for `event`, without a newline, into `buffer`; returns its
/// length. Never allocates. Format: "now=<s> seq=<n> t=<s> fsm <event>
/// <from>-><to>" or "now=<s> seq=<n> t=<s> safety <event> <details>",
/// followed by " [+N suppressed]" when the rate limit held back N lines of
/// its kind before it; a closing count is "now=<s> safety <event>: N more
/// suppressed".
std::size_t formatEvent(const LoopEvent& event, char* buffer, std::size_t capacity);

}  // namespace hoptune::robot
