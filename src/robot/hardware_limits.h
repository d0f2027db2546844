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
/// the limits it was validated against. The robot keeps its own copy, the
/// robot limits file (robot_limits.h); the robot-side binary checks the
/// parameters against that, refuses a file whose section is weaker in any
/// field (kHardwareLimitSides) and runs with the stricter of the two.
///
/// kHardwareLimitFields gives each field's key, unit, valid range and
/// meaning (common/field.h); docs/parameters.md prints it.

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "common/field.h"
#include "controller/fsm_params.h"

namespace hoptune::robot {

struct HardwareLimits {
  static constexpr double kFromModel = std::numeric_limits<double>::quiet_NaN();

  // From the model file.
  double current_max = kFromModel;     ///< Servovalve rated current.
  double hip_min = kFromModel;         ///< Hip stop, flexion side.
  double hip_max = kFromModel;         ///< Hip stop, extension side.
  double knee_min = kFromModel;        ///< Knee stop, most flexed.
  double knee_max = kFromModel;        ///< Knee stop, most extended.
  double ankle_min = kFromModel;       ///< Ankle stop, lower end.
  double ankle_max = kFromModel;       ///< Ankle stop, upper end.
  double leg_length_min = kFromModel;  ///< Shortest leg the knee stops allow.
  double leg_length_max = kFromModel;  ///< Longest leg the knee stops allow.

  // Bounds we chose.
  double leg_angle_min = -0.4;        ///< Lowest touchdown-angle bias θ_b.
  double leg_angle_max = 0.4;         ///< Highest touchdown-angle bias θ_b.
  double position_gain_max = 0.5;     ///< Largest k_p, k_1, k_2.
  double rate_gain_max = 0.005;       ///< Largest k_d.
  double speed_gain_max = 0.5;        ///< Largest k_f.
  double loop_period = 0.0005;        ///< Period of the robot's loop.
  double rate_cutoff_min = 5.0;       ///< Lowest rate_cutoff_frequency.
  double rate_cutoff_max = 250.0;     ///< Highest rate_cutoff_frequency.
  double fall_z_min_floor = 0.15;     ///< Lowest fall_z_min.
  double fall_phi_max_ceiling = 1.0;  ///< Highest fall_phi_max.

  // Sensor sanity (safety_monitor.h).
  double x_abs_max = 1000.0;              ///< Largest |x|.
  double z_min = -0.05;                   ///< Lowest z.
  double z_max = 1.5;                     ///< Highest z.
  double phi_abs_max = 3.14159265358979;  ///< Largest |φ|.
  double joint_margin = 0.3;              ///< Encoder reading beyond a stop.
  double linear_rate_max = 20.0;          ///< Largest rate of x and z.
  double pitch_rate_max = 50.0;           ///< Largest pitch rate.
  double joint_rate_max = 200.0;          ///< Largest joint rate.
};

/// Key, SI unit, valid range and meaning of one HardwareLimits field.
using HardwareLimitField = common::Field<HardwareLimits>;

/// One entry per field of HardwareLimits, in file order. The ranges are
/// what validateLimits() checks field by field: a joint stop, leg length,
/// leg angle or sensor range is any finite number, a bound on a gain, rate,
/// period or size is positive. The rules between fields (a min below its
/// max, the cut-off below the Nyquist frequency) are stated in the docs and
/// checked after the ranges.
inline constexpr std::array<HardwareLimitField, 27> kHardwareLimitFields{{
    {"current_max", "A", 0.0, 1.0, &HardwareLimits::current_max,
     "Servovalve rated current: i1_max, i2_max and every command stay within it. From the "
     "model file: hydraulics.rated_current (Table 1: 10 mA).",
     common::Ends::kOpenMin},
    common::anyFinite("hip_min", "rad", &HardwareLimits::hip_min,
                      "Hip joint stop, flexion side (thigh forward). From the model file: "
                      "leg.hip_min; below hip_max."),
    common::anyFinite("hip_max", "rad", &HardwareLimits::hip_max,
                      "Hip joint stop, extension side (thigh back). From the model file: "
                      "leg.hip_max."),
    common::anyFinite("knee_min", "rad", &HardwareLimits::knee_min,
                      "Knee joint stop, most flexed. From the model file: leg.knee_min; below "
                      "knee_max."),
    common::anyFinite("knee_max", "rad", &HardwareLimits::knee_max,
                      "Knee joint stop, most extended. From the model file: leg.knee_max."),
    common::anyFinite("ankle_min", "rad", &HardwareLimits::ankle_min,
                      "Ankle joint stop, lower end. From the model file: leg.ankle_min; below "
                      "ankle_max."),
    common::anyFinite("ankle_max", "rad", &HardwareLimits::ankle_max,
                      "Ankle joint stop, upper end. From the model file: leg.ankle_max."),
    common::positive("leg_length_min", "m", &HardwareLimits::leg_length_min,
                     "Shortest virtual leg the knee stops allow: the shorter of l √(5 + 4 cos q2) "
                     "at knee_min and knee_max, l = thigh.length (Table 1: 0.31 m); r_max, r_0 "
                     "and r_ret must not be shorter. From the model file; below leg_length_max."),
    common::anyFinite("leg_length_max", "m", &HardwareLimits::leg_length_max,
                      "Longest virtual leg the knee stops allow: the longer of l √(5 + 4 cos q2) "
                      "at knee_min and knee_max (Table 1: 0.52 m); r_max, r_0 and r_ret must not "
                      "be longer. From the model file."),
    common::anyFinite("leg_angle_min", "rad", &HardwareLimits::leg_angle_min,
                      "Lowest touchdown-angle bias θ_b of eq. (17). Our choice: ±0.4 rad (23°), "
                      "twice the baseline's 0.19 rad and inside the FSM's own ±0.5 rad; every leg "
                      "angle in it is reachable within the joint stops at every leg length. Below "
                      "leg_angle_max."),
    common::anyFinite("leg_angle_max", "rad", &HardwareLimits::leg_angle_max,
                      "Highest touchdown-angle bias θ_b of eq. (17); see leg_angle_min."),
    common::positive("position_gain_max", "A/rad", &HardwareLimits::position_gain_max,
                     "Largest position gain k_p, k_1, k_2. Our choice: a position error below 20 "
                     "mrad (1.1°) must not saturate a 10 mA valve (0.01 A / 0.02 rad); the "
                     "baseline uses at most 0.06."),
    common::positive("rate_gain_max", "A/(rad/s)", &HardwareLimits::rate_gain_max,
                     "Largest pitch-rate gain k_d. Our choice: 2 rad/s of rate estimate, about "
                     "one encoder count of noise differenced at 2 kHz and filtered at 50 Hz, must "
                     "not saturate the valve; the baseline uses 0.00055."),
    common::positive("speed_gain_max", "rad/(m/s)", &HardwareLimits::speed_gain_max,
                     "Largest forward-speed gain k_f of eq. (17). Our choice: 1 m/s of speed "
                     "error moves the touchdown angle by at most 0.5 rad."),
    common::positive("loop_period", "s", &HardwareLimits::loop_period,
                     "Period of the robot's control loop: sample_period must equal it exactly, "
                     "since the rate estimator assumes it (2 kHz, the paper's 0.5 ms timer task, "
                     "section 2.2)."),
    common::positive("rate_cutoff_min", "Hz", &HardwareLimits::rate_cutoff_min,
                     "Lowest cut-off rate_cutoff_frequency of the rate estimator. Our choice: 5 "
                     "Hz (lag τ ≤ 32 ms, short against a 0.15 s stance). Below rate_cutoff_max."),
    common::anyFinite("rate_cutoff_max", "Hz", &HardwareLimits::rate_cutoff_max,
                      "Highest cut-off rate_cutoff_frequency. Our choice: 250 Hz, a quarter of "
                      "the 1 kHz Nyquist frequency of the 2 kHz loop; below the Nyquist frequency "
                      "1/(2 loop_period)."),
    common::positive("fall_z_min_floor", "m", &HardwareLimits::fall_z_min_floor,
                     "fall_z_min must be at least this, so that the hip-height fall check cannot "
                     "be switched off. Our choice, below the 0.31 m shortest leg."),
    common::positive("fall_phi_max_ceiling", "rad", &HardwareLimits::fall_phi_max_ceiling,
                     "fall_phi_max must be at most this, so that the pitch fall check cannot be "
                     "switched off. Our choice: 57°."),
    common::positive("x_abs_max", "m", &HardwareLimits::x_abs_max,
                     "Largest |x| of the boom's horizontal encoder. Our choice."),
    common::anyFinite("z_min", "m", &HardwareLimits::z_min,
                      "Lowest reading of the hip-height encoder. Our choice: 5 cm below the "
                      "ground. Below z_max."),
    common::anyFinite("z_max", "m", &HardwareLimits::z_max,
                      "Highest reading of the hip-height encoder. Our choice: 1.5 m, well beyond "
                      "the 0.37–0.61 m of the 1 m/s baseline."),
    common::positive("phi_abs_max", "rad", &HardwareLimits::phi_abs_max,
                     "Largest |φ| of the pitch encoder: π, its wrap."),
    {"joint_margin", "rad", 0.0, common::kInfinity, &HardwareLimits::joint_margin,
     "How far a joint encoder may read beyond its stop before the frame is implausible; the "
     "stops are compliant. Our choice.",
     common::Ends::kOpenMax},
    common::positive("linear_rate_max", "m/s", &HardwareLimits::linear_rate_max,
                     "Largest plausible rate of x and z between two frames. Our choice; the 1 m/s "
                     "baseline peaks at 1.8 m/s."),
    common::positive("pitch_rate_max", "rad/s", &HardwareLimits::pitch_rate_max,
                     "Largest plausible pitch rate between two frames. Our choice; the baseline "
                     "peaks at 5.8 rad/s."),
    common::positive("joint_rate_max", "rad/s", &HardwareLimits::joint_rate_max,
                     "Largest plausible joint rate between two frames. Our choice; the baseline "
                     "peaks at 37 rad/s (the ankle at lift-off)."),
}};

/// Which way a limit may move and stay safe, so that a hardware file's own
/// `limits:` section may be stricter than the robot's but never weaker.
enum class LimitSide {
  kUpper,  ///< An upper bound (a largest value, a max stop): it may only be lower.
  kLower,  ///< A lower bound (a smallest value, a min stop): it may only be higher.
  kExact,  ///< A property of the robot (its loop period): it must be equal.
};

/// The safe side of one limit; `key` names its record in kHardwareLimitFields.
struct HardwareLimitSide {
  const char* key;
  LimitSide side;
};

/// One entry per record of kHardwareLimitFields, in the same order (checked
/// at compile time). The joint stops and leg lengths from the model may only
/// move inside: a min up, a max down. fall_z_min_floor is a lower bound on
/// fall_z_min, so a higher floor is stricter; joint_margin widens the
/// plausible joint range, so a smaller one is stricter.
inline constexpr std::array<HardwareLimitSide, 27> kHardwareLimitSides{{
    {"current_max", LimitSide::kUpper},
    {"hip_min", LimitSide::kLower},
    {"hip_max", LimitSide::kUpper},
    {"knee_min", LimitSide::kLower},
    {"knee_max", LimitSide::kUpper},
    {"ankle_min", LimitSide::kLower},
    {"ankle_max", LimitSide::kUpper},
    {"leg_length_min", LimitSide::kLower},
    {"leg_length_max", LimitSide::kUpper},
    {"leg_angle_min", LimitSide::kLower},
    {"leg_angle_max", LimitSide::kUpper},
    {"position_gain_max", LimitSide::kUpper},
    {"rate_gain_max", LimitSide::kUpper},
    {"speed_gain_max", LimitSide::kUpper},
    {"loop_period", LimitSide::kExact},
    {"rate_cutoff_min", LimitSide::kLower},
    {"rate_cutoff_max", LimitSide::kUpper},
    {"fall_z_min_floor", LimitSide::kLower},
    {"fall_phi_max_ceiling", LimitSide::kUpper},
    {"x_abs_max", LimitSide::kUpper},
    {"z_min", LimitSide::kLower},
    {"z_max", LimitSide::kUpper},
    {"phi_abs_max", LimitSide::kUpper},
    {"joint_margin", LimitSide::kUpper},
    {"linear_rate_max", LimitSide::kUpper},
    {"pitch_rate_max", LimitSide::kUpper},
    {"joint_rate_max", LimitSide::kUpper},
}};

/// What a side means, as messages and docs say it: "an upper bound, it may
/// only be lower", ...
const char* sideText(LimitSide side);

/// The limits a hardware file runs with on a robot whose own limits are
/// `robot`: for each field the stricter of `file` and `robot` along its
/// LimitSide. A `file` value on the weaker side of the robot's (or, for
/// kExact, a different one) is refused: ParamError naming `file_source`,
/// the field, its value, the robot's value, `robot_source` and the side.
/// Since nothing weaker passes, the result is `file`'s section with every
/// field at least as strict as the robot's. Both sets must pass
/// validateLimits() first.
HardwareLimits stricterLimits(const HardwareLimits& file, const std::string& file_source,
                              const HardwareLimits& robot, const std::string& robot_source);

/// Checks that the limits themselves make sense: every field finite and in
/// its range of kHardwareLimitFields (current_max in (0, 1] A, the gain,
/// rate, period and size bounds positive, joint_margin ≥ 0), each min below
/// its max, rate_cutoff_max below the Nyquist frequency 1/(2 loop_period).
/// Throws ParamError naming `source` and the field.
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

/// The reference of every limit in file order (docs/parameters.md): key,
/// unit, valid range, default ("–" for those from the model) and meaning,
/// which ends with the limit's safe side (kHardwareLimitSides).
std::vector<common::ReferenceRow> hardwareLimitsReference();

}  // namespace hoptune::robot
