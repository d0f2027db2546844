#include "controller/fsm_controller.h"

#include <cmath>
#include <optional>

#include "controller/four_bar.h"

namespace hoptune::controller {
namespace {

constexpr double kPi = 3.141592653589793238462643383279;

double clamp(double value, double low, double high) {
  return value < low ? low : (value > high ? high : value);
}

bool allFinite(const SensorReading& s) {
  return std::isfinite(s.t) && std::isfinite(s.x) && std::isfinite(s.z) &&
         std::isfinite(s.phi) && std::isfinite(s.q1) && std::isfinite(s.q2) &&
         std::isfinite(s.q3);
}

void fire(Event event, double t, FsmState& state) {
  state.last_event = event;
  state.last_event_time = t;
}

void fall(FallReason reason, double t, FsmState& state) {
  state.phase = Phase::kFallen;
  state.fall_reason = reason;
  fire(Event::kFall, t, state);
}

// Reset on entering a stance phase: the stance clock and the bottom guard.
void beginStance(double t, FsmState& state) {
  state.t_touchdown = t;
  state.q3dot_was_negative = false;
}

// Reset on entering SWING: the lift-off values of eqs. (19)–(20) and the
// touchdown target of eqs. (17)–(18).
void beginFlight(const SensorReading& s, const FsmParams& p, FsmState& state) {
  const VirtualLeg leg =
      idealForwardKinematics(LegJoints{s.q1, s.q2}, p.link_length);
  state.t_lift_off = s.t;
  state.theta_lift_off = leg.theta;
  state.r_lift_off = leg.r;
  state.theta_touchdown =
      touchdownAngle(state.estimator.rate.x, state.stance_time, p);
}

// Checks of "a situation that does not obey the transition rules"
// (section 4.4) on a finite reading; returns NONE when all pass.
FallReason fallCheck(const SensorReading& s, const FsmParams& p,
                     const FsmState& state) {
  // hip too low: z < fall_z_min → FALLEN
  if (s.z < p.fall_z_min) return FallReason::kHipTooLow;
  // pitch too large: |φ| > fall_phi_max → FALLEN
  if (std::abs(s.phi) > p.fall_phi_max) return FallReason::kPitchTooLarge;
  // stance too long: in stance and t − t_td > fall_stance_max → FALLEN
  if (isStance(state.phase) && s.t - state.t_touchdown > p.fall_stance_max) {
    return FallReason::kStanceTooLong;
  }
  // flight too long: in SWING and t − t_lo > fall_flight_max → FALLEN
  if (state.phase == Phase::kSwing &&
      s.t - state.t_lift_off > p.fall_flight_max) {
    return FallReason::kFlightTooLong;
  }
  return FallReason::kNone;
}

// bottom: q̇3 ≥ 0 after q̇3 < 0, both at least bottom_min_time after touchdown.
bool bottomGuard(const SensorReading& s, const FsmParams& p,
                 const FsmState& state) {
  return state.q3dot_was_negative && state.estimator.rate.q3 >= 0.0 &&
         s.t - state.t_touchdown >= p.bottom_min_time;
}

// At most one event per sample; lift-off has priority in every stance phase.
void transition(const SensorReading& s, const FsmParams& p, FsmState& state) {
  const double pitch_error = s.phi - p.phi_d;
  // Extension: switch events wait switch_debounce_time into the phase
  // (always true for the default 0, Table 2's events).
  if (isStance(state.phase) && !s.foot_switch &&
      s.t - state.t_touchdown >= p.switch_debounce_time) {
    // lift_off: sw = 0 → SWING (Table 2 lists POSE; any stance phase here)
    state.stance_time = s.t - state.t_touchdown;  // T_s of eq. (18)
    state.phase = Phase::kSwing;
    fire(Event::kLiftOff, s.t, state);
    beginFlight(s, p, state);
    return;
  }
  switch (state.phase) {
    case Phase::kSwing:
      if (s.t - state.t_lift_off < p.switch_debounce_time) return;
      if (s.foot_switch && pitch_error > 0.0) {
        // td_pos: sw = 1 and φ − φ_d > 0 → HOLD (Table 2)
        state.phase = Phase::kHold;
        fire(Event::kTdPos, s.t, state);
        beginStance(s.t, state);
      } else if (s.foot_switch) {
        // td_neg: sw = 1 and φ − φ_d ≤ 0 → PITCH (Table 2)
        state.phase = Phase::kPitch;
        fire(Event::kTdNeg, s.t, state);
        beginStance(s.t, state);
      }
      return;
    case Phase::kHold:
      if (pitch_error <= 0.0) {
        // phi_neg: φ − φ_d ≤ 0 → PITCH (Table 2)
        state.phase = Phase::kPitch;
        fire(Event::kPhiNeg, s.t, state);
      } else if (bottomGuard(s, p, state)) {
        // bottom before phi_neg: q̇3 ≥ 0 → EXTEND (our reading of Table 2)
        state.phase = Phase::kExtend;
        fire(Event::kBottom, s.t, state);
      }
      return;
    case Phase::kPitch:
      if (bottomGuard(s, p, state)) {
        // bottom: q̇3 ≥ 0 → EXTEND (Table 2)
        state.phase = Phase::kExtend;
        fire(Event::kBottom, s.t, state);
      }
      return;
    case Phase::kExtend: {
      const double r = measuredVirtualLeg(s.q1, s.q2, s.q3, p.link_length).r;
      // ext_max: r ≥ r_max or ż − ż_d > 0 → POSE (Table 2, with ż for z);
      // extension (ext_end_on_phidot = 1): r ≥ r_max or φ̇ ≤ phidot_ext.
      const bool rate_guard =
          p.ext_end_on_phidot != 0.0
              ? state.estimator.rate.phi <= p.phidot_ext
              : state.estimator.rate.z - p.zdot_d > 0.0;
      if (r >= p.r_max || rate_guard) {
        state.phase = Phase::kPose;
        fire(Event::kExtMax, s.t, state);
      }
      return;
    }
    case Phase::kPose:    // leaves only through lift_off, handled above
    case Phase::kFallen:  // absorbing, never reaches here
      return;
  }
}

// Swing law, eqs. (19)–(22); empty if the reference cannot be reached.
std::optional<CurrentCommand> swingCommand(const SensorReading& s,
                                           const FsmParams& p,
                                           const FsmState& state) {
  const double t = s.t - state.t_lift_off;  // time since lift-off
  // Body-relative target of eq. (19). Extension (touchdown_frame_world = 1):
  // θ_f is a world leg angle, so the body-relative target is θ_f − φ with
  // the pitch of this sample (docs/conventions.md: world angle = θ + φ).
  const double theta_target = p.touchdown_frame_world != 0.0
                                  ? state.theta_touchdown - s.phi
                                  : state.theta_touchdown;
  const double theta_ref = swingAngleReference(  // eq. (19)
      t, state.theta_lift_off, theta_target, p.f_s);
  const double r_ref = clamp(  // eq. (20), corrected, within the reach
      legLengthReference(t, state.r_lift_off, p.r_ret, p.r_0, p.f_r),
      minReach(p.link_length), maxReach(p.link_length));
  const std::optional<LegJoints> q_ref =
      idealInverseKinematics(VirtualLeg{r_ref, theta_ref}, p.link_length);
  if (!q_ref) return std::nullopt;
  CurrentCommand command;
  command.i1 = -p.k_1 * (s.q1 - q_ref->q1);  // eq. (21)
  command.i2 = -p.k_2 * (s.q2 - q_ref->q2);  // eq. (22)
  return command;
}

}  // namespace

double attitudeCommand(double phi, double phi_rate, bool one_sided,
                       const FsmParams& params) {
  const double pitch_error = phi - params.phi_d;
  // eq. (15): one-sided, acts only for φ − φ_d ≤ 0
  if (one_sided && pitch_error > 0.0) return 0.0;
  // Table 2 PITCH / eq. (15): −K_p (φ − φ_d); extension: − K_d φ̇
  return -params.k_p * pitch_error - params.k_d * phi_rate;
}

bool isStance(Phase phase) {
  return phase == Phase::kHold || phase == Phase::kPitch ||
         phase == Phase::kExtend || phase == Phase::kPose;
}

double touchdownAngle(double xdot, double stance_time,
                      const FsmParams& params) {
  // eq. (18), neutral angle; the clamp keeps asin defined at any speed.
  const double theta_neutral =
      std::asin(clamp(xdot * stance_time / (2.0 * params.r_0), -1.0, 1.0));
  // eq. (17), Raibert foot placement; k_neutral (extension, 1 = the paper)
  // scales the neutral angle of eq. (18).
  return params.k_neutral * theta_neutral + params.k_f * (xdot - params.xdot_d) + params.theta_b;
}

double swingAngleReference(double t, double theta_lift_off,
                           double theta_touchdown, double f_s) {
  if (t <= 0.0) return theta_lift_off;
  if (t >= 1.0 / (2.0 * f_s)) return theta_touchdown;  // held at θ_f
  // eq. (19)
  return 0.5 * (theta_lift_off + theta_touchdown) +
         0.5 * (theta_lift_off - theta_touchdown) * std::cos(2.0 * kPi * f_s * t);
}

double legLengthReference(double t, double r_lift_off, double r_ret,
                          double r_0, double f_r) {
  if (t <= 0.0) return r_lift_off;
  if (t >= 1.0 / f_r) return r_0;  // held at r_0
  // eq. (20) corrected: the printed last term −(r_lo − r_0)(1 − f_r t) is
  // replaced by −(r_lo − r_0) f_r t, so r̄(0) = r_lo and r̄(1/f_r) = r_0.
  return 0.5 * (r_lift_off + r_ret) +
         0.5 * (r_lift_off - r_ret) * std::cos(2.0 * kPi * f_r * t) -
         (r_lift_off - r_0) * f_r * t;
}

FsmState initialState(const FsmParams& params, Phase start) {
  FsmState state;
  state.phase = start;
  state.stance_time = params.stance_time_initial;
  return state;
}

CurrentCommand step(const SensorReading& s, const FsmParams& p,
                    FsmState& state) {
  // FALLEN is absorbing: zero currents and a frozen state.
  if (state.phase == Phase::kFallen) return CurrentCommand{};

  // fall: a non-finite sensor value → FALLEN (checked before it can reach
  // the filter memory)
  if (!allFinite(s)) {
    fall(FallReason::kNonFiniteSensor, s.t, state);
    return CurrentCommand{};
  }
  // fall: t ≤ t_previous → FALLEN (the estimator assumes periodic samples)
  if (state.started && !(s.t > state.t_previous)) {
    fall(FallReason::kTimeNotIncreasing, s.t, state);
    return CurrentCommand{};
  }

  updateRates(s, p.sample_period, p.rate_cutoff_frequency, state.estimator);
  state.t_previous = s.t;
  if (!state.started) {
    // First sample: start the clock of the initial phase.
    state.started = true;
    if (state.phase == Phase::kSwing) beginFlight(s, p, state);
    if (isStance(state.phase)) beginStance(s.t, state);
  }

  const FallReason reason = fallCheck(s, p, state);
  if (reason != FallReason::kNone) {
    fall(reason, s.t, state);
    return CurrentCommand{};
  }

  // Memory of the bottom guard: q̇3 < 0 seen after bottom_min_time.
  if (isStance(state.phase) && s.t - state.t_touchdown >= p.bottom_min_time &&
      state.estimator.rate.q3 < 0.0) {
    state.q3dot_was_negative = true;
  }

  transition(s, p, state);

  // Control action of the (new) phase, Table 2.
  const double phi_rate = state.estimator.rate.phi;
  CurrentCommand command;
  switch (state.phase) {
    case Phase::kHold:
      // Table 2: i1 = 0, i2 = 0. Extension (hold_attitude = 1): the
      // two-sided attitude law of PITCH also acts in HOLD.
      if (p.hold_attitude != 0.0) {
        command.i1 = attitudeCommand(s.phi, phi_rate, false, p);
      }
      break;
    case Phase::kPose:  // i1 = 0, i2 = 0
      break;
    case Phase::kPitch:
      // Table 2: −K_p (φ − φ_d); extension: − K_d φ̇ (0 for K_d = 0)
      command.i1 = attitudeCommand(s.phi, phi_rate, false, p);
      break;
    case Phase::kExtend:
      // eq. (15), one-sided; extension (pitch_two_sided = 1): both signs of
      // φ − φ_d; extension: − K_d φ̇ (0 for K_d = 0)
      command.i1 = attitudeCommand(s.phi, phi_rate, p.pitch_two_sided == 0.0, p);
      command.i2 = p.i_c;  // eq. (16)
      break;
    case Phase::kSwing: {
      const std::optional<CurrentCommand> swing = swingCommand(s, p, state);
      if (!swing) {
        fall(FallReason::kInvalidCommand, s.t, state);
        return CurrentCommand{};
      }
      command = *swing;
      break;
    }
    case Phase::kFallen:  // unreachable: transition() never enters FALLEN
      return CurrentCommand{};
  }
  if (!std::isfinite(command.i1) || !std::isfinite(command.i2)) {
    fall(FallReason::kInvalidCommand, s.t, state);
    return CurrentCommand{};
  }
  // Saturation to the current limits, every sample.
  command.i1 = clamp(command.i1, -p.i1_max, p.i1_max);
  command.i2 = clamp(command.i2, -p.i2_max, p.i2_max);
  return command;
}

const char* toString(Phase phase) {
  switch (phase) {
    case Phase::kHold: return "HOLD";
    case Phase::kPitch: return "PITCH";
    case Phase::kExtend: return "EXTEND";
    case Phase::kPose: return "POSE";
    case Phase::kSwing: return "SWING";
    case Phase::kFallen: return "FALLEN";
  }
  return "unknown";
}

const char* toString(Event event) {
  switch (event) {
    case Event::kNone: return "none";
    case Event::kTdPos: return "td_pos";
    case Event::kTdNeg: return "td_neg";
    case Event::kPhiNeg: return "phi_neg";
    case Event::kBottom: return "bottom";
    case Event::kExtMax: return "ext_max";
    case Event::kLiftOff: return "lift_off";
    case Event::kFall: return "fall";
  }
  return "unknown";
}

const char* toString(FallReason reason) {
  switch (reason) {
    case FallReason::kNone: return "none";
    case FallReason::kNonFiniteSensor: return "non_finite_sensor";
    case FallReason::kTimeNotIncreasing: return "time_not_increasing";
    case FallReason::kHipTooLow: return "hip_too_low";
    case FallReason::kPitchTooLarge: return "pitch_too_large";
    case FallReason::kStanceTooLong: return "stance_too_long";
    case FallReason::kFlightTooLong: return "flight_too_long";
    case FallReason::kInvalidCommand: return "invalid_command";
  }
  return "unknown";
}

}  // namespace hoptune::controller
