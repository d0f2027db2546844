#include "robot/robot_loop.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>

#include "common/exact_number.h"

namespace hoptune::robot {
namespace {

LoopEvent safetyEvent(SafetyEvent what, double now, const SensorFrame& frame) {
  LoopEvent e;
  e.kind = LoopEvent::Kind::kSafety;
  e.safety = what;
  e.now = now;
  e.seq = frame.seq;
  e.t = frame.reading.t;
  return e;
}

// The watchdog event: `value` is the time without a valid frame in ms.
LoopEvent watchdogEvent(double now, const SensorFrame& frame, const SafetyState& safety) {
  LoopEvent e = safetyEvent(SafetyEvent::kWatchdog, now, frame);
  e.value = 1000.0 * (now - safety.last_valid_now);
  return e;
}

// The frame clock after one datagram; `t` is NaN for one that did not decode.
double tickFrameClock(double t, const LoopConfig& config, LoopState& state) {
  if (!state.clock_started) {
    state.clock_started = true;
    state.clock = std::isfinite(t) ? t : 0.0;
  } else if (std::isfinite(t) && t > state.clock) {
    state.clock = t;
  } else {
    state.clock += config.limits.loop_period;
  }
  return state.clock;
}

CommandFrame reply(const SensorFrame& frame, const LoopState& state, CommandStatus status,
                   const controller::CurrentCommand& command, SafetyEvent event) {
  CommandFrame out;
  out.seq = frame.seq;
  out.t = frame.reading.t;
  out.command = command;
  out.status = status;
  out.phase = static_cast<std::uint8_t>(state.fsm.phase);
  out.event = static_cast<std::uint8_t>(event);
  return out;
}

CommandFrame safeReply(const SensorFrame& frame, LoopState& state) {
  ++state.replies_safe;
  return reply(frame, state, CommandStatus::kSafe, controller::CurrentCommand{}, state.safety.safe_reason);
}

}  // namespace

void pushEvent(LoopEvents& events, LoopState& state, const LoopEvent& event) {
  if (events.size < LoopEvents::kCapacity) {
    events.items[events.size++] = event;
  } else {
    ++state.events_dropped;
  }
}

LoopConfig loopConfig(const HardwareParams& hardware, double watchdog, bool frame_clock) {
  LoopConfig config;
  config.params = hardware.params;
  config.limits = hardware.limits;
  config.safety.watchdog = watchdog;
  config.frame_clock = frame_clock;
  return config;
}

LoopState initialLoopState(const LoopConfig& config) {
  LoopState state;
  state.fsm = initialState(config.params, controller::Phase::kSwing);
  return state;
}

CommandFrame handleFrame(const SensorFrame& frame, double now, const LoopConfig& config,
                         LoopState& state, LoopEvents& events) {
  if (config.frame_clock) now = tickFrameClock(frame.reading.t, config, state);
  const FrameVerdict verdict = checkFrame(frame, now, config.limits, config.safety, state.safety);
  if (verdict.entered_safe) pushEvent(events, state, watchdogEvent(now, frame, state.safety));
  if (verdict.missing > 0) {
    LoopEvent gap = safetyEvent(SafetyEvent::kSequenceGap, now, frame);
    gap.count = verdict.missing;
    pushEvent(events, state, gap);
  }
  if (state.safety.safe) return safeReply(frame, state);
  if (!verdict.accept) {
    // Refused: the FSM does not see the frame; the last (saturated) command
    // is held, as the valves' zero-order hold would do without a reply.
    LoopEvent refused = safetyEvent(verdict.event, now, frame);
    refused.channel = verdict.channel;
    refused.value = verdict.value;
    pushEvent(events, state, refused);
    ++state.replies_held;
    return reply(frame, state, CommandStatus::kHeld, state.last_command, verdict.event);
  }

  const controller::Phase before = state.fsm.phase;
  const controller::CurrentCommand command = step(frame.reading, config.params, state.fsm);
  if (state.fsm.phase != before) {
    LoopEvent transition;
    transition.kind = LoopEvent::Kind::kFsmTransition;
    transition.now = now;
    transition.seq = frame.seq;
    transition.t = frame.reading.t;
    transition.fsm_event = state.fsm.last_event;
    transition.from = before;
    transition.to = state.fsm.phase;
    pushEvent(events, state, transition);
  }
  if (state.fsm.phase == controller::Phase::kFallen) {
    // fall detected by the FSM → safe state
    enterSafeState(SafetyEvent::kFall, now, state.safety);
    LoopEvent fall = safetyEvent(SafetyEvent::kFall, now, frame);
    fall.fall = state.fsm.fall_reason;
    pushEvent(events, state, fall);
    return safeReply(frame, state);
  }
  state.last_command = saturate(command, config.params.i1_max, config.params.i2_max);
  ++state.replies_ok;
  return reply(frame, state, CommandStatus::kOk, state.last_command,
               verdict.missing > 0 ? SafetyEvent::kSequenceGap : SafetyEvent::kNone);
}

bool handleDatagram(const std::uint8_t* data, std::size_t size, double now,
                    const LoopConfig& config, LoopState& state, CommandFrame& out,
                    LoopEvents& events) {
  SensorFrame frame;
  const DecodeError error = decodeSensorFrame(data, size, frame);
  if (error != DecodeError::kNone) {
    if (config.frame_clock) now = tickFrameClock(std::nan(""), config, state);
    ++state.decode_errors;
    LoopEvent e;
    e.kind = LoopEvent::Kind::kSafety;
    e.safety = SafetyEvent::kDecodeError;
    e.now = now;
    e.decode = error;
    e.count = size;
    pushEvent(events, state, e);
    // The watchdog still runs: garbage is not a valid frame. When it trips
    // here, this pass is the only one that can tell the robot (the next
    // datagram finds the loop already safe, and a socket kept busy by
    // garbage never goes idle), so the safe command goes out now.
    SensorFrame newest;
    newest.seq = state.safety.newest_seq;
    newest.reading = state.safety.last_valid;
    if (!checkWatchdog(now, config.safety, state.safety)) return false;
    pushEvent(events, state, watchdogEvent(now, newest, state.safety));
    out = safeReply(newest, state);
    return true;
  }
  out = handleFrame(frame, now, config, state, events);
  return true;
}

bool handleIdle(double now, const LoopConfig& config, LoopState& state, CommandFrame& out,
                LoopEvents& events) {
  if (config.frame_clock || !checkWatchdog(now, config.safety, state.safety)) return false;
  SensorFrame newest;
  newest.seq = state.safety.newest_seq;
  newest.reading = state.safety.last_valid;
  pushEvent(events, state, watchdogEvent(now, newest, state.safety));
  out = safeReply(newest, state);
  return true;
}

CommandFrame handleStop(double now, int signal, const LoopConfig& config, LoopState& state,
                        LoopEvents& events) {
  if (config.frame_clock) now = state.clock;
  // stop signal → safe state (a latched one keeps its reason)
  enterSafeState(SafetyEvent::kStopped, now, state.safety);
  SensorFrame newest;
  newest.seq = state.safety.newest_seq;
  newest.reading = state.safety.last_valid;
  LoopEvent stopped = safetyEvent(SafetyEvent::kStopped, now, newest);
  stopped.count = static_cast<std::uint64_t>(signal);
  pushEvent(events, state, stopped);
  // Not an answer to a frame: not counted in replies_safe.
  return reply(newest, state, CommandStatus::kSafe, controller::CurrentCommand{},
               state.safety.safe_reason);
}

namespace {

// The length snprintf() wrote into `capacity` bytes (0 on an error).
std::size_t written(int n, std::size_t capacity) {
  if (n < 0) return 0;
  return static_cast<std::size_t>(n) < capacity ? static_cast<std::size_t>(n) : capacity - 1;
}

}  // namespace

std::size_t formatEvent(const LoopEvent& event, char* buffer, std::size_t capacity) {
  if (capacity == 0) return 0;
  buffer[0] = '\0';
  if (event.kind == LoopEvent::Kind::kSuppressed) {
    return written(std::snprintf(buffer, capacity, "now=%.6f safety %s: %" PRIu64 " more suppressed",
                                 event.now, toString(event.safety), event.suppressed),
                   capacity);
  }
  const std::uint32_t a = event.peer_address;
  const unsigned p = event.peer_port;
  char t[common::kExactNumberMaxLength + 1];
  char value[common::kExactNumberMaxLength + 1];
  common::formatExact(event.t, t, sizeof t);
  common::formatExact(event.value, value, sizeof value);
  int n = 0;
  if (event.kind == LoopEvent::Kind::kFsmTransition) {
    n = std::snprintf(buffer, capacity, "now=%.6f seq=%" PRIu64 " t=%s fsm %s %s->%s", event.now,
                      event.seq, t, toString(event.fsm_event), toString(event.from),
                      toString(event.to));
  } else if (event.kind == LoopEvent::Kind::kRobotLatched) {
    n = std::snprintf(buffer, capacity, "now=%.6f seq=%" PRIu64 " t=%s robot %u.%u.%u.%u:%u latched",
                      event.now, event.seq, t, a >> 24, (a >> 16) & 0xFFu, (a >> 8) & 0xFFu,
                      a & 0xFFu, p);
  } else {
    switch (event.safety) {
      case SafetyEvent::kSequenceGap:
        n = std::snprintf(buffer, capacity,
                          "now=%.6f seq=%" PRIu64 " t=%s safety %s missing=%" PRIu64, event.now,
                          event.seq, t, toString(event.safety), event.count);
        break;
      case SafetyEvent::kWatchdog:
        n = std::snprintf(buffer, capacity,
                          "now=%.6f seq=%" PRIu64
                          " t=%s safety %s no valid frame for %.3f ms -> SAFE",
                          event.now, event.seq, t, toString(event.safety), event.value);
        break;
      case SafetyEvent::kFall:
        n = std::snprintf(buffer, capacity, "now=%.6f seq=%" PRIu64 " t=%s safety %s %s -> SAFE",
                          event.now, event.seq, t, toString(event.safety), toString(event.fall));
        break;
      case SafetyEvent::kStopped:
        n = std::snprintf(buffer, capacity,
                          "now=%.6f seq=%" PRIu64 " t=%s safety %s signal=%" PRIu64 " -> SAFE",
                          event.now, event.seq, t, toString(event.safety), event.count);
        break;
      case SafetyEvent::kStranger:
        n = std::snprintf(buffer, capacity,
                          "now=%.6f seq=- t=- safety %s from %u.%u.%u.%u:%u (%" PRIu64
                          " bytes ignored)",
                          event.now, toString(event.safety), a >> 24, (a >> 16) & 0xFFu,
                          (a >> 8) & 0xFFu, a & 0xFFu, p, event.count);
        break;
      case SafetyEvent::kDecodeError:
        n = std::snprintf(buffer, capacity,
                          "now=%.6f seq=- t=- safety %s %s (%" PRIu64 " bytes dropped)", event.now,
                          toString(event.safety), toString(event.decode), event.count);
        break;
      default:
        n = std::snprintf(
            buffer, capacity, "now=%.6f seq=%" PRIu64 " t=%s safety %s channel=%s value=%s -> HELD",
            event.now, event.seq, t, toString(event.safety), toString(event.channel), value);
        break;
    }
  }
  std::size_t length = written(n, capacity);
  if (event.suppressed > 0 && length + 1 < capacity) {
    length += written(std::snprintf(buffer + length, capacity - length, " [+%" PRIu64 " suppressed]",
                                    event.suppressed),
                      capacity - length);
  }
  return length;
}

}  // namespace hoptune::robot
