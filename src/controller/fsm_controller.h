#pragma once
/// @file
/// The finite-state-machine hopping controller of S.-H. Hyon, T. Emura and
/// T. Mita, "Dynamics-based control of a one-legged hopping robot",
/// section 4: stance laws eqs. (15)–(16), flight laws eqs. (17)–(22), and the
/// states and events of Table 2 (Fig. 19).
///
/// Shape: command = step(sensor reading, parameters, state). The whole
/// controller state is the plain struct FsmState; step() keeps nothing
/// anywhere else, allocates nothing and is deterministic, so the simulation
/// adapter and the robot call the same function. Sign conventions are those
/// of docs/conventions.md.
///
/// States and control actions (Table 2):
///   HOLD    i1 = 0, i2 = 0   (extension hold_attitude = 1: i1 as in PITCH)
///   PITCH   i1 = −K_p (φ − φ_d) − K_d φ̇, i2 = 0   (K_d: extension, 0 =
///           the paper)
///   EXTEND  i1 = eq. (15): −K_p (φ − φ_d) − K_d φ̇ if φ ≤ φ_d, else 0;
///           i2 = i_c   (K_d and, with pitch_two_sided = 1, acting for
///           either sign of φ − φ_d: extensions)
///   POSE    i1 = 0, i2 = 0
///   SWING   i_j = −K_j (q_j − q̄_j), eqs. (21)–(22), q̄ = IK(r̄(t), θ̄(t))
///   FALLEN  i1 = 0, i2 = 0 (our addition: latched safe state)
/// Events (sw = foot switch):
///   td_pos   SWING → HOLD     sw = 1 and φ − φ_d > 0
///   td_neg   SWING → PITCH    sw = 1 and φ − φ_d ≤ 0
///   phi_neg  HOLD → PITCH     φ − φ_d ≤ 0
///   bottom   PITCH → EXTEND   q̇3 ≥ 0, and also HOLD → EXTEND when the
///            bottom comes before phi_neg (our reading: Table 2 does not say
///            what HOLD does at the bottom; staying in HOLD would skip the
///            knee thrust of the whole stance)
///   ext_max  EXTEND → POSE    r ≥ r_max or ż − ż_d > 0; with the
///            extension ext_end_on_phidot = 1: r ≥ r_max or φ̇ ≤ phidot_ext
///   lift_off any stance state (HOLD, PITCH, EXTEND, POSE) → SWING, sw = 0
///            (Table 2 lists it for POSE; a stance may end earlier)
///   fall     any state → FALLEN (our addition, see FallReason)
///   Extension switch_debounce_time (0 = Table 2): td_pos/td_neg fire only
///   once the flight, lift_off only once the stance, has lasted that long.
///
/// Our readings and corrections of the paper, each marked in the code too:
///  - ext_max: the printed table says "z − z_d > 0", but eq. (16) and the
///    text define ż_d as a desired vertical *speed*, so the guard uses ż.
///  - ext_max uses the measured hip→toe distance r (general kinematics with
///    the actual q3), because the spring stretches in stance and q3 ≠ q2.
///  - bottom: the estimated q̇3 still carries the flight motion just after
///    touchdown. We read "bottom" as the end of the spring's stretch: it
///    fires on the first sample with q̇3 ≥ 0 after a sample with q̇3 < 0,
///    counting only samples at least bottom_min_time after touchdown.
///  - eq. (20) as printed, (r_lo + r_ret)/2 + (r_lo − r_ret)/2 cos(2π f_r t)
///    − (r_lo − r_0)(1 − f_r t), equals r_0 at t = 0 instead of r_lo. We
///    implement the reading that meets the stated intent (start at r_lo,
///    retract towards r_ret mid-flight, arrive at r_0):
///      r̄ = (r_lo + r_ret)/2 + (r_lo − r_ret)/2 cos(2π f_r t)
///          − (r_lo − r_0) f_r t            for t ≤ 1/f_r, then r̄ = r_0,
///    clamped to the reach [l, 3 l] of the four-bar.
///  - θ, θ_lo, θ_f, θ̄ are all the body-relative virtual-leg angle (from
///    −z_B), as in the paper, whose IK of the four-bar is body-relative; the
///    body pitch φ is not added to the touchdown angle of eqs. (17)–(18).
///    Extension (touchdown_frame_world = 1): θ_f is read as the world leg
///    angle (from −z_W, Raibert's foot placement, ref. [1] of the paper;
///    eq. (18)'s neutral angle is a world angle), so the swing target of
///    eq. (19) is θ_f − φ, with φ of the current sample.
///  - θ_lo and r_lo come from the ideal four-bar kinematics of the measured
///    (q1, q2), so that q̄ = q at the lift-off sample and the swing command
///    starts without a jump; ẋ in eqs. (17)–(18) is the estimated hip speed
///    at the lift-off sample, and θ_f is computed once, at lift-off.
///  - T_s in eq. (18) is the measured duration (touchdown → lift-off) of the
///    stance that just ended, stance_time_initial before the first one.
///  - The asin argument of eq. (18) is clamped to [−1, 1].
///
/// Sample timing: at most one event fires per sample. The command returned
/// is that of the phase after the event, so a touchdown sample already gets
/// the stance law. Every command is saturated to ±i1_max, ±i2_max.

#include "controller/controller_io.h"
#include "controller/fsm_params.h"
#include "controller/rate_estimator.h"

namespace hoptune::controller {

/// Discrete states of Table 2, plus the latched safe state FALLEN.
enum class Phase { kHold, kPitch, kExtend, kPose, kSwing, kFallen };

/// Events of Table 2 (names as in the paper), plus `FALL` into FALLEN.
enum class Event { kNone, kTdPos, kTdNeg, kPhiNeg, kBottom, kExtMax, kLiftOff, kFall };

/// Why the controller entered FALLEN.
enum class FallReason {
  kNone,               ///< Not fallen (or started in FALLEN).
  kNonFiniteSensor,    ///< A field of the sensor reading is NaN or infinite.
  kTimeNotIncreasing,  ///< The time stamp did not increase.
  kHipTooLow,          ///< z < fall_z_min.
  kPitchTooLarge,      ///< |φ| > fall_phi_max.
  kStanceTooLong,      ///< Stance lasted longer than fall_stance_max.
  kFlightTooLong,      ///< Flight lasted longer than fall_flight_max.
  kInvalidCommand,     ///< Non-finite command or unreachable swing
                        ///< reference; only possible with parameters that
                        ///< were not validated.
};

/// The complete state of the controller.
struct FsmState {
  Phase phase = Phase::kSwing;         ///< Current discrete state.
  Event last_event = Event::kNone;     ///< Last event that fired.
  double last_event_time = 0.0;       ///< Time stamp of last_event [s].
  FallReason fall_reason = FallReason::kNone;  ///< Set on entering FALLEN.
  bool started = false;          ///< False until the first sample is seen.
  double t_previous = 0.0;       ///< Time stamp of the previous sample [s].
  double t_touchdown = 0.0;      ///< Start of the current/last stance [s].
  double t_lift_off = 0.0;       ///< Start of the current/last flight [s].
  double theta_lift_off = 0.0;   ///< θ_lo of eq. (19) [rad].
  double r_lift_off = 0.0;       ///< r_lo of eq. (20) [m].
  double theta_touchdown = 0.0;  ///< Touchdown target θ_f, eq. (17): body-
                                 ///< relative, or world with
                                 ///< touchdown_frame_world = 1 [rad].
  double stance_time = 0.0;      ///< T_s of eq. (18) [s].
  bool q3dot_was_negative = false;  ///< q̇3 < 0 seen in this stance, after
                                    ///< bottom_min_time (bottom guard).
  RateEstimatorState estimator;  ///< Filter memory of the rate estimator.
};

/// State before the first sample: phase `start`, T_s = stance_time_initial.
/// The first call to step() then starts the clock of that phase: for SWING
/// it takes the lift-off values from the first reading (the robot is
/// dropped, Section 5), for a stance phase it takes the touchdown time.
FsmState initialState(const FsmParams& params, Phase start = Phase::kSwing);

/// One controller sample. `params` must have passed validate() (step()
/// does not re-check it). Returns the saturated servovalve currents.
CurrentCommand step(const SensorReading& reading, const FsmParams& params,
                    FsmState& state);

/// True for HOLD, PITCH, EXTEND and POSE.
bool isStance(Phase phase);

/// Touchdown angle θ_f of eqs. (17)–(18) for hip speed ẋ and stance time T_s:
/// θ_f = k_n asin(clamp(ẋ T_s / (2 r_0), −1, 1)) + K_f (ẋ − ẋ_d) + θ_b
/// [rad], k_n = k_neutral (extension; 1 = the paper's eq. (17)–(18)).
double touchdownAngle(double xdot, double stance_time, const FsmParams& params);

/// Swing reference θ̄ of eq. (19) at time t after lift-off; θ_f for
/// t ≥ 1/(2 f_s) (and θ_lo for t < 0) [rad].
double swingAngleReference(double t, double theta_lift_off,
                           double theta_touchdown, double f_s);

/// Leg-length reference r̄ of eq. (20) as corrected above, at time t after
/// lift-off, before clamping to the reach of the four-bar [m].
double legLengthReference(double t, double r_lift_off, double r_ret,
                          double r_0, double f_r);

/// Stance attitude law: −K_p (φ − φ_d) − K_d φ̇, or 0 if `one_sided` and
/// φ − φ_d > 0 (eq. (15) as printed). K_d = 0 gives Table 2's PITCH law
/// (one_sided = false) and eq. (15) (one_sided = true) exactly [A].
double attitudeCommand(double phi, double phi_rate, bool one_sided,
                       const FsmParams& params);

/// Names for logs: "HOLD", ..., "td_pos", ..., "hip_too_low", ...
const char* toString(Phase phase);
const char* toString(Event event);
const char* toString(FallReason reason);

}  // namespace hoptune::controller
