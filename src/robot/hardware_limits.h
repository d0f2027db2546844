#pragma once
/// @file
/// The limits of the robot that a parameter set must respect before it may
/// run on the hardware, and the plausibility bounds of its sensors.
///
/// Three groups of fields:
///  - *From the model file* (NaN here; `hoptune export` copies them from the
///    model the tuning used, see src/sim/hardware_export.h, so the model file
///    stays their single source): the servovalve rated current, the joint
///    stops and the leg-length range those stops allow.
///  - *Bounds we chose* on the tunable gains, the touchdown-angle range, the
///    rate estimator of the 2 kHz loop and the fall detection. Each default
///    is a documented choice, not a catalogue value.
///  - *Sensor sanity*: the range and the largest rate of change a valid
///    sensor frame may show (safety_monitor.h).
///
/// Everything is SI. A hardware parameter file (hardware_params.h) carries
/// the limits it was validated against, and the robot-side binary saturates
/// and checks with the limits of its file.

#include <array>
#include <limits>
#include <string>

#include "controller/fsm_params.h"

namespace hoptune::robot {

struct HardwareLimits {
  static constexpr double kFromModel = std::numeric_limits<double>::quiet_NaN();

  // From the model file.
  /// Servovalve rated current: |i1_max|, |i2_max| and every command stay
  /// within it [A] (model: hydraulics.rated_current, Table 1: 10 mA).
  double current_max = kFromModel;
  /// Hip joint stops [rad] (model: leg.hip_min, leg.hip_max).
  double hip_min = kFromModel;
  double hip_max = kFromModel;
  /// Knee joint stops [rad] (model: leg.knee_min, leg.knee_max).
  double knee_min = kFromModel;
  double knee_max = kFromModel;
  /// Ankle joint stops [rad] (model: leg.ankle_min, leg.ankle_max).
  double ankle_min = kFromModel;
  double ankle_max = kFromModel;
  /// Virtual leg lengths the knee stops allow, l √(5 + 4 cos q2) at
  /// knee_min and knee_max (Table 1: 0.31–0.52 m); r_max, r_0 and r_ret must
  /// lie inside [m].
  double leg_length_min = kFromModel;
  double leg_length_max = kFromModel;

  // Bounds we chose.
  /// Range of the touchdown-angle bias θ_b of eq. (17) [rad]. Our choice:
  /// ±0.4 rad (23°), twice the baseline's 0.19 rad and inside the FSM's own
  /// ±0.5 rad; every leg angle in it is reachable within the joint stops at
  /// every leg length.
  double leg_angle_min = -0.4;
  double leg_angle_max = 0.4;
  /// Largest position gain k_p, k_1, k_2 [A/rad]. Our choice: a position
  /// error below 20 mrad (1.1°) must not saturate a 10 mA valve
  /// (0.01 A / 0.02 rad); the baseline uses at most 0.06.
  double position_gain_max = 0.5;
  /// Largest pitch-rate gain k_d [A/(rad/s)]. Our choice: 2 rad/s of rate
  /// estimate, about one encoder count of noise differenced at 2 kHz and
  /// filtered at 50 Hz, must not saturate the valve; the baseline uses
  /// 0.00055.
  double rate_gain_max = 0.005;
  /// Largest forward-speed gain k_f of eq. (17) [rad/(m/s)]. Our choice:
  /// 1 m/s of speed error moves the touchdown angle by at most 0.5 rad.
  double speed_gain_max = 0.5;
  /// Period of the robot's control loop: sample_period must equal it
  /// exactly, since the rate estimator assumes it (2 kHz, the paper's
  /// 0.5 ms timer task, section 2.2) [s].
  double loop_period = 0.0005;
  /// Range of the rate estimator's cut-off [Hz]. Our choice: at least 5 Hz
  /// (lag τ ≤ 32 ms, short against a 0.15 s stance) and at most 250 Hz, a
  /// quarter of the 1 kHz Nyquist frequency of the 2 kHz loop.
  double rate_cutoff_min = 5.0;
  double rate_cutoff_max = 250.0;
  /// fall_z_min must be at least this, so that the hip-height fall check
  /// cannot be switched off [m]. Our choice, below the 0.31 m shortest leg.
  double fall_z_min_floor = 0.15;
  /// fall_phi_max must be at most this, so that the pitch fall check cannot
  /// be switched off [rad]. Our choice: 57°.
  double fall_phi_max_ceiling = 1.0;

  // Sensor sanity (safety_monitor.h).
  /// Largest |x| of the boom's horizontal encoder [m]. Our choice.
  double x_abs_max = 1000.0;
  /// Range of the hip-height encoder [m]. Our choice: 5 cm below the ground
  /// to 1.5 m, well beyond the 0.37–0.61 m of the 1 m/s baseline.
  double z_min = -0.05;
  double z_max = 1.5;
  /// Largest |φ| of the pitch encoder [rad]: π, its wrap.
  double phi_abs_max = 3.14159265358979;
  /// How far a joint encoder may read beyond its stop before the frame is
  /// implausible; the stops are compliant [rad]. Our choice.
  double joint_margin = 0.3;
  /// Largest plausible rate of x and z between two frames [m/s]. Our
  /// choice; the 1 m/s baseline peaks at 1.8 m/s.
  double linear_rate_max = 20.0;
  /// Largest plausible pitch rate between two frames [rad/s]. Our choice;
  /// the baseline peaks at 5.8 rad/s.
  double pitch_rate_max = 50.0;
  /// Largest plausible joint rate between two frames [rad/s]. Our choice;
  /// the baseline peaks at 37 rad/s (the ankle at lift-off).
  double joint_rate_max = 200.0;
};

/// Key and SI unit of one HardwareLimits field.
struct HardwareLimitField {
  const char* key;
  const char* unit;
  double HardwareLimits::*member;
};

/// One entry per field of HardwareLimits, in file order.
inline constexpr std::array<HardwareLimitField, 27> kHardwareLimitFields{{
    {"current_max", "A", &HardwareLimits::current_max},
    {"hip_min", "rad", &HardwareLimits::hip_min},
    {"hip_max", "rad", &HardwareLimits::hip_max},
    {"knee_min", "rad", &HardwareLimits::knee_min},
    {"knee_max", "rad", &HardwareLimits::knee_max},
    {"ankle_min", "rad", &HardwareLimits::ankle_min},
    {"ankle_max", "rad", &HardwareLimits::ankle_max},
    {"leg_length_min", "m", &HardwareLimits::leg_length_min},
    {"leg_length_max", "m", &HardwareLimits::leg_length_max},
    {"leg_angle_min", "rad", &HardwareLimits::leg_angle_min},
    {"leg_angle_max", "rad", &HardwareLimits::leg_angle_max},
    {"position_gain_max", "A/rad", &HardwareLimits::position_gain_max},
    {"rate_gain_max", "A/(rad/s)", &HardwareLimits::rate_gain_max},
    {"speed_gain_max", "rad/(m/s)", &HardwareLimits::speed_gain_max},
    {"loop_period", "s", &HardwareLimits::loop_period},
    {"rate_cutoff_min", "Hz", &HardwareLimits::rate_cutoff_min},
    {"rate_cutoff_max", "Hz", &HardwareLimits::rate_cutoff_max},
    {"fall_z_min_floor", "m", &HardwareLimits::fall_z_min_floor},
    {"fall_phi_max_ceiling", "rad", &HardwareLimits::fall_phi_max_ceiling},
    {"x_abs_max", "m", &HardwareLimits::x_abs_max},
    {"z_min", "m", &HardwareLimits::z_min},
    {"z_max", "m", &HardwareLimits::z_max},
    {"phi_abs_max", "rad", &HardwareLimits::phi_abs_max},
    {"joint_margin", "rad", &HardwareLimits::joint_margin},
    {"linear_rate_max", "m/s", &HardwareLimits::linear_rate_max},
    {"pitch_rate_max", "rad/s", &HardwareLimits::pitch_rate_max},
    {"joint_rate_max", "rad/s", &HardwareLimits::joint_rate_max},
}};

/// Checks that the limits themselves make sense: every field finite,
/// current_max in (0, 1] A, each min below its max, the gain, rate and
/// period bounds positive, rate_cutoff_max below the Nyquist frequency
/// 1/(2 loop_period), joint_margin ≥ 0. Throws ParamError naming `source`
/// and the field.
void validateLimits(const HardwareLimits& limits, const std::string& source);

/// Checks a parameter set against the hardware: validate(params) first,
/// then validateLimits(limits), then
///  - i1_max, i2_max in (0, current_max]; i_c ≤ i2_max;
///  - r_max, r_0, r_ret in [leg_length_min, leg_length_max];
///  - θ_b in [leg_angle_min, leg_angle_max], and every leg (r, θ) with r in
///    the leg-length range and θ in the leg-angle range reachable by the
///    ideal four-bar of link_length within the hip and knee stops;
///  - k_p, k_1, k_2 ≤ position_gain_max; k_d ≤ rate_gain_max;
///    k_f ≤ speed_gain_max;
///  - sample_period == loop_period exactly; rate_cutoff_frequency in
///    [rate_cutoff_min, rate_cutoff_max];
///  - fall_z_min ≥ fall_z_min_floor; fall_phi_max ≤ fall_phi_max_ceiling.
/// Throws ParamError naming `source`, the field, its value, the hardware
/// range and the limit it comes from.
void validateForHardware(const controller::FsmParams& params, const HardwareLimits& limits,
                         const std::string& source);

}  // namespace hoptune::robot
