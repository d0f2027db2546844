#pragma once
/// @file
/// The safety layer between the robot's sensor frames and the FSM
/// controller: it decides, frame by frame, whether a frame may reach
/// controller::step(), and when the robot must go to the safe state.
///
/// A frame is *refused* (the FSM does not see it; the last command is held)
/// when, checked in this order:
///   1. its seq equals the newest seq seen (STALE_SEQUENCE: a repeat), is
///      older (OUT_OF_ORDER), or is more than `sequence_window` ahead of it
///      (SEQUENCE_JUMP: implausible, a forged or corrupted seq; such a frame
///      does not move the newest seq, so the robot's next frame is taken);
///   2. a value is NaN or infinite (NON_FINITE);
///   3. its time stamp does not increase over the last valid frame
///      (TIME_NOT_INCREASING);
///   4. a value is outside its plausible range (OUT_OF_RANGE): |x| ≤
///      x_abs_max, z in [z_min, z_max], |φ| ≤ phi_abs_max, each joint within
///      its stops widened by joint_margin (hardware_limits.h);
///   5. a value moved further since the last valid frame than its largest
///      plausible rate allows over the elapsed time stamps (JUMP).
/// A valid frame with seq more than one above the newest is accepted and
/// reported as SEQUENCE_GAP with the number of missing frames.
///
/// The sequence reference is the seq of the first valid frame. Before it,
/// frames are judged on their values only, and a refused one leaves no
/// reference behind (a forged frame before the robot's first could
/// otherwise make all of the robot's frames stale or out of order). After
/// it, every frame that passes check 1 moves the newest seq, refused for
/// its values or not.
///
/// The *safe state* (zero currents, latched until restart) is entered
///  - by the watchdog: no valid frame for more than `watchdog` seconds of
///    the monitor's clock `now` (checked on every frame and between
///    frames), or a valid frame whose time stamp is more than `watchdog`
///    after the last valid one (the robot's own clock says frames were
///    missing);
///  - on a fall detected by the FSM (the caller reports it, FALL);
///  - when a stop signal ends the loop (the caller reports it, STOPPED).
/// The watchdog is armed by the first valid frame.
///
/// `now` is the monitor's clock in seconds: the receive time on the robot
/// (a monotonic clock), or the frame clock when a recorded or simulated
/// stream is fed faster or slower than real time (robot_loop.h).
///
/// Pure: all state is in SafetyState, nothing is allocated.

#include <cstdint>

#include "controller/controller_io.h"
#include "robot/frame_protocol.h"
#include "robot/hardware_limits.h"

namespace hoptune::robot {

/// Safety events; the values are sent in the command frame's event byte.
enum class SafetyEvent : std::uint8_t {
  kNone = 0,
  kNonFinite = 1,
  kOutOfRange = 2,
  kJump = 3,
  kStaleSequence = 4,
  kOutOfOrder = 5,
  kTimeNotIncreasing = 6,
  kSequenceGap = 7,
  kWatchdog = 8,
  kFall = 9,
  kDecodeError = 10,
  kStopped = 11,  ///< A stop signal (SIGTERM, SIGINT) ended the loop: safe state.
  kSequenceJump = 12,  ///< seq implausibly far ahead of the newest: held.
  kStranger = 13,      ///< A datagram from another address than the robot's: ignored.
};

/// The last SafetyEvent code, for readers that map names back to codes.
inline constexpr SafetyEvent kLastSafetyEvent = SafetyEvent::kStranger;

/// The sensor channel a refusal is about.
enum class SensorChannel : std::uint8_t { kNone, kT, kX, kZ, kPhi, kQ1, kQ2, kQ3 };

struct SafetyConfig {
  /// Longest time without a valid frame before the safe state [s].
  double watchdog = 0.010;
  /// Largest plausible advance of seq over the newest seq seen [frames]; a
  /// frame further ahead is refused (SEQUENCE_JUMP). Our choice: 2^16
  /// frames are 33 s at 2 kHz, far beyond any gap the loop survives (frames
  /// missing for more than the watchdog time, 20 at 10 ms, are the safe
  /// state), so only a forged or corrupted seq is refused. In [1, 2^63].
  std::uint64_t sequence_window = std::uint64_t{1} << 16;
};

struct SafetyState {
  bool safe = false;                            ///< Latched safe state.
  SafetyEvent safe_reason = SafetyEvent::kNone;  ///< WATCHDOG, FALL or STOPPED.
  double safe_since = 0.0;                      ///< `now` on entering it [s].
  /// Newest seq seen since the first valid frame (the sequence reference).
  std::uint64_t newest_seq = 0;
  bool have_valid = false;                      ///< A valid frame has been seen.
  double last_valid_now = 0.0;                  ///< `now` of the last valid frame [s].
  controller::SensorReading last_valid;                     ///< The last valid reading.
  std::uint64_t frames = 0;                     ///< Frames checked.
  std::uint64_t refused = 0;                    ///< Frames kept from the FSM (refused, or safe).
  std::uint64_t missing = 0;                    ///< Frames missing (sequence gaps).
};

/// The monitor's decision about one frame.
struct FrameVerdict {
  bool accept = false;                          ///< The frame may reach the FSM.
  bool entered_safe = false;                    ///< The safe state was entered on this frame.
  SafetyEvent event = SafetyEvent::kNone;        ///< Why refused, or SEQUENCE_GAP.
  SensorChannel channel = SensorChannel::kNone;  ///< Offending channel.
  double value = 0.0;                           ///< Offending value.
  std::uint64_t missing = 0;                    ///< Frames missing before this one.
};

/// Checks one decoded frame received at `now` and updates `state`.
FrameVerdict checkFrame(const SensorFrame& frame, double now, const HardwareLimits& limits,
                        const SafetyConfig& config, SafetyState& state);

/// The watchdog between frames: enters the safe state and returns true when
/// no valid frame came for more than config.watchdog before `now`.
bool checkWatchdog(double now, const SafetyConfig& config, SafetyState& state);

/// The `now` at which checkWatchdog() would trip; +∞ while unarmed or safe.
double watchdogDeadline(const SafetyConfig& config, const SafetyState& state);

/// Enters the latched safe state (no effect if already safe).
void enterSafeState(SafetyEvent reason, double now, SafetyState& state);

/// Each current clamped to ±its limit; a non-finite current becomes 0.
controller::CurrentCommand saturate(const controller::CurrentCommand& command, double i1_max, double i2_max);

const char* toString(SafetyEvent event);
const char* toString(SensorChannel channel);

}  // namespace hoptune::robot
