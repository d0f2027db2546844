#include "robot/safety_monitor.h"

#include <cmath>
#include <limits>

namespace hoptune::robot {
namespace {

FrameVerdict refuse(SafetyEvent event, SensorChannel channel, double value, FrameVerdict verdict,
                    SafetyState& state) {
  verdict.accept = false;
  verdict.event = event;
  verdict.channel = channel;
  verdict.value = value;
  ++state.refused;
  return verdict;
}

struct Channel {
  SensorChannel id;
  double controller::SensorReading::*member;
};

constexpr Channel kChannels[] = {
    {SensorChannel::kT, &controller::SensorReading::t},   {SensorChannel::kX, &controller::SensorReading::x},
    {SensorChannel::kZ, &controller::SensorReading::z},   {SensorChannel::kPhi, &controller::SensorReading::phi},
    {SensorChannel::kQ1, &controller::SensorReading::q1}, {SensorChannel::kQ2, &controller::SensorReading::q2},
    {SensorChannel::kQ3, &controller::SensorReading::q3},
};

// Plausible range of a position channel (t has none).
void rangeOf(SensorChannel c, const HardwareLimits& l, double& low, double& high) {
  switch (c) {
    case SensorChannel::kX:
      low = -l.x_abs_max;
      high = l.x_abs_max;
      return;
    case SensorChannel::kZ:
      low = l.z_min;
      high = l.z_max;
      return;
    case SensorChannel::kPhi:
      low = -l.phi_abs_max;
      high = l.phi_abs_max;
      return;
    case SensorChannel::kQ1:
      low = l.hip_min - l.joint_margin;
      high = l.hip_max + l.joint_margin;
      return;
    case SensorChannel::kQ2:
      low = l.knee_min - l.joint_margin;
      high = l.knee_max + l.joint_margin;
      return;
    case SensorChannel::kQ3:
      low = l.ankle_min - l.joint_margin;
      high = l.ankle_max + l.joint_margin;
      return;
    case SensorChannel::kT:
    case SensorChannel::kNone: break;
  }
  low = -std::numeric_limits<double>::infinity();
  high = std::numeric_limits<double>::infinity();
}

// Largest plausible rate of a position channel.
double rateOf(SensorChannel c, const HardwareLimits& l) {
  switch (c) {
    case SensorChannel::kX:
    case SensorChannel::kZ: return l.linear_rate_max;
    case SensorChannel::kPhi: return l.pitch_rate_max;
    case SensorChannel::kQ1:
    case SensorChannel::kQ2:
    case SensorChannel::kQ3: return l.joint_rate_max;
    case SensorChannel::kT:
    case SensorChannel::kNone: break;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

void enterSafeState(SafetyEvent reason, double now, SafetyState& state) {
  if (state.safe) return;
  state.safe = true;
  state.safe_reason = reason;
  state.safe_since = now;
}

double watchdogDeadline(const SafetyConfig& config, const SafetyState& state) {
  if (!state.have_valid || state.safe) return std::numeric_limits<double>::infinity();
  return state.last_valid_now + config.watchdog;
}

bool checkWatchdog(double now, const SafetyConfig& config, SafetyState& state) {
  // watchdog: no valid frame for more than `watchdog` → safe state
  if (state.safe || !state.have_valid || !(now - state.last_valid_now > config.watchdog)) {
    return false;
  }
  enterSafeState(SafetyEvent::kWatchdog, now, state);
  return true;
}

FrameVerdict checkFrame(const SensorFrame& frame, double now, const HardwareLimits& limits,
                        const SafetyConfig& config, SafetyState& state) {
  FrameVerdict verdict;
  ++state.frames;
  verdict.entered_safe = checkWatchdog(now, config, state);

  // 1. Sequence: a repeat, an older frame or an implausible jump ahead
  // never reaches the FSM.
  // The reference is the first valid frame's seq: before it, there is none.
  const bool reference = state.have_valid;
  if (reference && frame.seq == state.newest_seq) {
    return refuse(SafetyEvent::kStaleSequence, SensorChannel::kNone, static_cast<double>(frame.seq),
                  verdict, state);
  }
  if (reference && frame.seq < state.newest_seq) {
    return refuse(SafetyEvent::kOutOfOrder, SensorChannel::kNone, static_cast<double>(frame.seq),
                  verdict, state);
  }
  if (reference && frame.seq - state.newest_seq > config.sequence_window) {
    return refuse(SafetyEvent::kSequenceJump, SensorChannel::kNone, static_cast<double>(frame.seq),
                  verdict, state);
  }
  verdict.missing = reference ? frame.seq - state.newest_seq - 1 : 0;
  if (reference) {
    state.missing += verdict.missing;
    state.newest_seq = frame.seq;
  }
  if (state.safe) return refuse(SafetyEvent::kNone, SensorChannel::kNone, 0.0, verdict, state);

  const controller::SensorReading& r = frame.reading;
  // 2. Every value finite.
  for (const Channel& c : kChannels) {
    if (!std::isfinite(r.*(c.member))) {
      return refuse(SafetyEvent::kNonFinite, c.id, r.*(c.member), verdict, state);
    }
  }
  // 3. Time stamps increase.
  if (state.have_valid && !(r.t > state.last_valid.t)) {
    return refuse(SafetyEvent::kTimeNotIncreasing, SensorChannel::kT, r.t, verdict, state);
  }
  // 4. Plausible ranges.
  for (const Channel& c : kChannels) {
    double low = 0.0, high = 0.0;
    rangeOf(c.id, limits, low, high);
    const double v = r.*(c.member);
    if (!(v >= low && v <= high)) {
      return refuse(SafetyEvent::kOutOfRange, c.id, v, verdict, state);
    }
  }
  if (state.have_valid) {
    const double dt = r.t - state.last_valid.t;
    // watchdog on the robot's clock: the time stamps say no valid frame for
    // more than `watchdog` → safe state
    if (dt > config.watchdog) {
      enterSafeState(SafetyEvent::kWatchdog, now, state);
      verdict.entered_safe = true;
      return refuse(SafetyEvent::kNone, SensorChannel::kT, r.t, verdict, state);
    }
    // 5. Plausible change since the last valid frame: |Δy| ≤ rate_max · Δt.
    for (const Channel& c : kChannels) {
      if (c.id == SensorChannel::kT) continue;
      const double change = std::abs(r.*(c.member) - state.last_valid.*(c.member));
      if (!(change <= rateOf(c.id, limits) * dt)) {
        return refuse(SafetyEvent::kJump, c.id, r.*(c.member), verdict, state);
      }
    }
  }
  verdict.accept = true;
  if (verdict.missing > 0) verdict.event = SafetyEvent::kSequenceGap;
  if (!reference) state.newest_seq = frame.seq;  // the first valid frame: the reference
  state.have_valid = true;
  state.last_valid = r;
  state.last_valid_now = now;
  return verdict;
}

controller::CurrentCommand saturate(const controller::CurrentCommand& command, double i1_max, double i2_max) {
  auto clamp = [](double v, double limit) {
    if (!std::isfinite(v)) return 0.0;
    return v < -limit ? -limit : (v > limit ? limit : v);
  };
  return controller::CurrentCommand{clamp(command.i1, i1_max), clamp(command.i2, i2_max)};
}

const char* toString(SafetyEvent event) {
  switch (event) {
    case SafetyEvent::kNone: return "none";
    case SafetyEvent::kNonFinite: return "non_finite";
    case SafetyEvent::kOutOfRange: return "out_of_range";
    case SafetyEvent::kJump: return "jump";
    case SafetyEvent::kStaleSequence: return "stale_sequence";
    case SafetyEvent::kOutOfOrder: return "out_of_order";
    case SafetyEvent::kTimeNotIncreasing: return "time_not_increasing";
    case SafetyEvent::kSequenceGap: return "sequence_gap";
    case SafetyEvent::kWatchdog: return "watchdog";
    case SafetyEvent::kFall: return "fall";
    case SafetyEvent::kDecodeError: return "decode_error";
    case SafetyEvent::kStopped: return "stopped";
    case SafetyEvent::kSequenceJump: return "sequence_jump";
    case SafetyEvent::kStranger: return "stranger";
  }
  return "unknown";
}

const char* toString(SensorChannel channel) {
  switch (channel) {
    case SensorChannel::kNone: return "-";
    case SensorChannel::kT: return "t";
    case SensorChannel::kX: return "x";
    case SensorChannel::kZ: return "z";
    case SensorChannel::kPhi: return "phi";
    case SensorChannel::kQ1: return "q1";
    case SensorChannel::kQ2: return "q2";
    case SensorChannel::kQ3: return "q3";
  }
  return "unknown";
}

}  // namespace hoptune::robot
