#pragma once
/// @file
/// Parameters of the hopping FSM controller of Hyon, Emura and Mita,
/// "Dynamics-based control of a one-legged hopping robot", section 4
/// (eqs. (15)–(22), Table 2), plus the settings our implementation adds:
/// current limits, rate estimator and fall detection.
///
/// Every field is SI (docs/conventions.md), in memory and in the file. The
/// in-class defaults are a first hand-chosen guess (ours, not the paper's:
/// its Table 3 did not survive in our copy) meant to be tuned in simulation.
///
/// File format: one flat YAML map, one key per field, key = field name,
/// value = a plain (unquoted) number in the SI unit of the field. No key
/// carries a unit suffix, so nothing is converted on load; this keeps
/// read(write(p)) == p bit for bit, which lets a study reproduce a candidate
/// exactly from its file. Loading follows the rules of every input file
/// (common/yaml_reader.h: size cap, one document, plain string keys, one
/// number grammar) and refuses unknown, missing and duplicate keys, values
/// that are not plain numbers, and values outside the field's range; the
/// message names the file, the key, the value and the range.
///
/// kFsmParamFields is the single source of truth for the key, unit, valid
/// range and meaning of each field (common/field.h); the member comments
/// below only name the quantities, and docs/parameters.md prints the table.

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "common/field.h"

namespace hoptune::controller {

struct FsmParams {
  // Stance, eqs. (15)–(16) and Table 2.
  double k_p = 0.05;    ///< Pitch gain K_p, eq. (15).
  double phi_d = -0.1;  ///< Desired body pitch φ_d, eq. (15).
  double zdot_d = 0.3;  ///< Desired vertical hip speed ż_d, eq. (16).
  double i_c = 0.006;   ///< Knee current i_c during EXTEND, eq. (16).
  double r_max = 0.50;  ///< Maximal virtual leg length r_max (ext_max).

  // Flight, eqs. (17)–(22).
  double k_f = 0.05;     ///< Forward-speed gain K_f, eq. (17).
  double theta_b = 0.2;  ///< Touchdown-angle bias θ_b, eq. (17).
  double r_0 = 0.45;     ///< Nominal leg length r_0, eqs. (18), (20).
  double r_ret = 0.38;   ///< Retracted leg length r_ret, eq. (20).
  double f_s = 3.0;      ///< Swing frequency f_s, eq. (19).
  double f_r = 6.0;      ///< Retraction frequency f_r, eq. (20).
  double k_1 = 0.05;     ///< Hip position gain K_1, eq. (21).
  double k_2 = 0.05;     ///< Knee position gain K_2, eq. (22).
  double xdot_d = 1.0;   ///< Desired forward speed ẋ_d, eq. (17).
  double stance_time_initial = 0.2;  ///< First T_s of eq. (18).

  // Actuators and geometry.
  double i1_max = 0.010;      ///< Hip current limit.
  double i2_max = 0.010;      ///< Knee current limit.
  double link_length = 0.18;  ///< Link length l (Table 1).

  // Rate estimator (rate_estimator.h).
  double sample_period = 0.0005;        ///< Controller sample period T.
  double rate_cutoff_frequency = 50.0;  ///< Rate filter cut-off f_c.

  // Event and fall detection (our additions; the paper only says that a
  // situation that does not obey the transition rules implies falling).
  double bottom_min_time = 0.01;  ///< Earliest `bottom` after touchdown.
  double fall_z_min = 0.20;       ///< Fall below this hip height.
  double fall_phi_max = 0.8;      ///< Fall beyond this |φ|.
  double fall_stance_max = 0.5;   ///< Fall after a longer stance.
  double fall_flight_max = 1.0;   ///< Fall after a longer flight.

  // Extensions of the paper's laws (our additions, studies/section5/README.md
  // "Extensions that made it hop"). Each default reproduces the paper's law
  // exactly; 0/1 switches are doubles because the table holds doubles, and
  // validate() accepts only 0 or 1 for them.
  double touchdown_frame_world = 0.0;  ///< Switch: θ_f in the world frame.
  double k_d = 0.0;                    ///< Pitch-rate damping K_d.
  double pitch_two_sided = 0.0;        ///< Switch: two-sided EXTEND hip law.
  double hold_attitude = 0.0;          ///< Switch: attitude law in HOLD.
  double ext_end_on_phidot = 0.0;      ///< Switch: φ̇ ext_max guard.
  double k_neutral = 1.0;              ///< Neutral-angle gain k_n, eq. (18).
  double switch_debounce_time = 0.0;   ///< Foot-switch debounce time.
  double phidot_ext = 0.0;             ///< Threshold of the φ̇ guard.
};

/// Key, SI unit, valid (closed) range and meaning of one FsmParams field.
using FsmParamField = common::Field<FsmParams>;

/// One entry per field of FsmParams, in file order. The optimizer may use
/// [min, max] as box bounds, except for the 0/1 switches (unit "-",
/// isSwitch()), which take only the values 0 and 1.
inline constexpr std::array<FsmParamField, 33> kFsmParamFields{{
    {"k_p", "A/rad", 0.0, 1.0, &FsmParams::k_p, "Pitch gain K_p of eq. (15)."},
    {"phi_d", "rad", -0.5, 0.5, &FsmParams::phi_d,
     "Desired body pitch φ_d of eq. (15) and of the td/phi_neg events."},
    {"zdot_d", "m/s", -1.0, 2.0, &FsmParams::zdot_d,
     "Desired vertical hip speed ż_d of eq. (16); `ext_max` fires when "
     "ż − ż_d > 0."},
    {"i_c", "A", 0.0, 0.01, &FsmParams::i_c,
     "Constant knee current i_c during EXTEND, eq. (16)."},
    {"r_max", "m", 0.1, 1.0, &FsmParams::r_max,
     "Maximal virtual leg length r_max; `ext_max` fires when the measured "
     "r ≥ r_max. Also within the four-bar's reach [l, 3 l], l = "
     "link_length."},
    {"k_f", "rad/(m/s)", 0.0, 1.0, &FsmParams::k_f,
     "Forward-speed gain K_f of eq. (17)."},
    {"theta_b", "rad", -0.5, 0.5, &FsmParams::theta_b,
     "Touchdown-angle bias θ_b of eq. (17)."},
    {"r_0", "m", 0.1, 1.0, &FsmParams::r_0,
     "Nominal leg length r_0 of eqs. (18) and (20). Also within [l, 3 l]."},
    {"r_ret", "m", 0.1, 1.0, &FsmParams::r_ret,
     "Retracted leg length r_ret of eq. (20). Also within [l, 3 l]."},
    {"f_s", "Hz", 0.5, 50.0, &FsmParams::f_s,
     "Swing frequency f_s of eq. (19); θ̄ reaches θ_f at 1/(2 f_s)."},
    {"f_r", "Hz", 0.5, 50.0, &FsmParams::f_r,
     "Retraction frequency f_r of eq. (20); r̄ reaches r_0 at 1/f_r."},
    {"k_1", "A/rad", 0.0, 1.0, &FsmParams::k_1,
     "Hip position gain K_1 of eq. (21)."},
    {"k_2", "A/rad", 0.0, 1.0, &FsmParams::k_2,
     "Knee position gain K_2 of eq. (22)."},
    {"xdot_d", "m/s", -3.0, 3.0, &FsmParams::xdot_d,
     "Desired forward speed ẋ_d of eq. (17)."},
    {"stance_time_initial", "s", 0.01, 1.0, &FsmParams::stance_time_initial,
     "Stance time T_s used by eq. (18) before the first stance has been "
     "measured."},
    {"i1_max", "A", 0.0, 0.01, &FsmParams::i1_max,
     "Hip current limit, |i1| ≤ i1_max (servovalve rated current 10 mA)."},
    {"i2_max", "A", 0.0, 0.01, &FsmParams::i2_max,
     "Knee current limit, |i2| ≤ i2_max (servovalve rated current 10 mA)."},
    {"link_length", "m", 0.05, 0.5, &FsmParams::link_length,
     "Length l of thigh, shank and foot (Table 1: 0.18 m)."},
    {"sample_period", "s", 1e-5, 0.01, &FsmParams::sample_period,
     "Controller sample period T (the paper's 0.5 ms timer task)."},
    {"rate_cutoff_frequency", "Hz", 0.1, 1000.0,
     &FsmParams::rate_cutoff_frequency,
     "Cut-off f_c of the rate low-pass filter (rate_estimator.h). Also below "
     "the Nyquist frequency 1/(2 T), T = sample_period."},
    {"bottom_min_time", "s", 0.0, 0.1, &FsmParams::bottom_min_time,
     "Minimum time after touchdown before `bottom` may fire, so that the "
     "estimated q̇3 no longer carries the flight motion (the default is about "
     "three filter time constants)."},
    {"fall_z_min", "m", 0.0, 1.0, &FsmParams::fall_z_min,
     "Hip height below which the robot has fallen."},
    {"fall_phi_max", "rad", 0.0, 1.5, &FsmParams::fall_phi_max,
     "Largest admissible |φ|; beyond it the robot has fallen."},
    {"fall_stance_max", "s", 0.05, 5.0, &FsmParams::fall_stance_max,
     "Longest admissible stance (touchdown to lift-off)."},
    {"fall_flight_max", "s", 0.05, 10.0, &FsmParams::fall_flight_max,
     "Longest admissible flight (lift-off to touchdown, or start to the "
     "first touchdown)."},
    {"touchdown_frame_world", "-", 0.0, 1.0, &FsmParams::touchdown_frame_world,
     "Switch, 0 or 1. 0: θ_f of eq. (17) is a body-relative leg angle (from "
     "−z_B), as the paper's body-relative IK reads. 1 (extension): θ_f is "
     "the world leg angle (from −z_W, Raibert's foot placement), so the "
     "swing servo places the leg at θ_f − φ relative to the body, with φ of "
     "the current sample."},
    {"k_d", "A/(rad/s)", 0.0, 1.0, &FsmParams::k_d,
     "Pitch-rate damping K_d of the stance attitude law (extension): "
     "i1 = −K_p (φ − φ_d) − K_d φ̇ in PITCH and EXTEND, φ̇ the estimated "
     "rate. 0 is the paper's law."},
    {"pitch_two_sided", "-", 0.0, 1.0, &FsmParams::pitch_two_sided,
     "Switch, 0 or 1. 0: eq. (15) as printed, the EXTEND hip law acts only "
     "when φ ≤ φ_d. 1 (extension): the EXTEND hip law acts for either sign "
     "of φ − φ_d (Raibert's stance attitude servo)."},
    {"hold_attitude", "-", 0.0, 1.0, &FsmParams::hold_attitude,
     "Switch, 0 or 1. 1 (extension): the attitude law of PITCH also acts in "
     "HOLD; 0: HOLD commands i1 = 0 (Table 2)."},
    {"ext_end_on_phidot", "-", 0.0, 1.0, &FsmParams::ext_end_on_phidot,
     "Switch, 0 or 1. 1 (extension): ext_max fires on r ≥ r_max or "
     "φ̇ ≤ phidot_ext, instead of r ≥ r_max or ż − ż_d > 0 (Table 2): the "
     "knee thrust, the only nose-down stance action, lasts until the nose-up "
     "pitch rate is cancelled."},
    {"k_neutral", "1", 0.0, 2.0, &FsmParams::k_neutral,
     "Gain k_n on the neutral angle of eq. (18) (extension): θ_f = "
     "k_n asin(ẋ T_s / (2 r_0)) + K_f (ẋ − ẋ_d) + θ_b. Eq. (18) assumes the "
     "symmetric stance of a telescoping leg; our leg's ankle spring rotates "
     "the virtual leg as it compresses, so the measured neutral angle grows "
     "more slowly with ẋ. 1 is the paper's law."},
    {"switch_debounce_time", "s", 0.0, 0.1, &FsmParams::switch_debounce_time,
     "Foot-switch debounce (extension): lift_off fires only once the stance "
     "has lasted switch_debounce_time, td_pos/td_neg only once the flight "
     "has. A toe that bounces at touchdown or drags at lift-off then neither "
     "restarts the swing nor measures a few-ms T_s for eq. (18). 0 is "
     "Table 2's switch events."},
    {"phidot_ext", "rad/s", -10.0, 10.0, &FsmParams::phidot_ext,
     "Pitch-rate threshold of the φ̇ ext_max guard (used only when "
     "ext_end_on_phidot = 1)."},
}};

/// The entry of kFsmParamFields with this key, or nullptr.
const FsmParamField* findFsmParamField(std::string_view key);

/// True for a 0/1 switch of an extension: unit "-" and range [0, 1];
/// validate() accepts only 0 or 1 for it.
bool isSwitch(const FsmParamField& field);

/// A parameter set or file that cannot be used. what() names the source
/// (file), the key, the offending value and the valid range.
class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Checks every field against its range in kFsmParamFields, then the checks
/// that involve two fields: r_max, r_0 and r_ret within the reach
/// [l, 3 l] of the four-bar, rate_cutoff_frequency < 1/(2 sample_period),
/// and the 0/1 switches (touchdown_frame_world, pitch_two_sided,
/// hold_attitude, ext_end_on_phidot) exactly 0 or 1.
/// Throws ParamError naming `source` on the first violation.
void validate(const FsmParams& params, const std::string& source = "FsmParams");

/// Parses and validates YAML text; `source` names it in error messages.
FsmParams fsmParamsFromYaml(const std::string& yaml_text,
                            const std::string& source);

/// Reads and validates a parameter file. Throws ParamError.
FsmParams readFsmParams(const std::string& path);

/// YAML text of all fields in kFsmParamFields order, each value in the
/// shortest form that reads back to the same double, with its unit and range
/// as a comment.
std::string fsmParamsToYaml(const FsmParams& params);

/// Writes fsmParamsToYaml(params) to `path`. Throws ParamError if the file
/// cannot be written. Does not validate: a study may record a rejected set.
void writeFsmParams(const FsmParams& params, const std::string& path);

/// The reference of every field in file order (docs/parameters.md): key,
/// unit, valid range, default and meaning, numbers written as in the file.
std::vector<common::ReferenceRow> fsmParamsReference();

}  // namespace hoptune::controller
