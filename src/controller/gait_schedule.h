#pragma once
/// @file
/// A speed-scheduled gait: a gait library (one tuned FSM parameter set per
/// desired speed) and a desired-speed profile over time. At each flight apex
/// the controller takes the library's set for the profile's current speed,
/// with ẋ_d set to that speed; nowhere else, so a stance always runs one set
/// from touchdown to lift-off, and the θ_f computed at lift-off (eq. (17))
/// uses the set that the stance ran.
///
/// The set for a speed v between two tuned speeds v_i ≤ v ≤ v_{i+1}:
///  - GaitBlend::kInterpolate (the default): every numeric field linearly
///    interpolated, p = (1 − w) p_i + w p_{i+1}, w = (v − v_i)/(v_{i+1} − v_i);
///    exactly p_i at v = v_i (w = 0) and p_{i+1} at v = v_{i+1} (w = 1), a
///    field equal in both sets keeps its value exactly, and each blend is
///    clamped to [min, max] of its two ends against rounding;
///  - GaitBlend::kNearest: the set of the nearest tuned speed (the lower one
///    at the midpoint).
/// The 0/1 switches, sample_period and link_length must be the same in every
/// set of a library (the same law on the same robot). Then every field's
/// valid range and every two-field check of validate() (reach [l, 3 l],
/// Nyquist) is an interval for each field, and a blend lies between its
/// two valid ends, so an interpolated set of valid sets is valid:
/// validateGaitLibrary() before the run is enough.
///
/// The apex is detected from what the controller already has: the first
/// sample of a flight (SWING) at which the estimated hip speed ż is ≤ 0,
/// after a sample of the same flight with ż > 0. The estimate lags the true
/// ż by about 1/(2π f_c) (rate_estimator.h), 3 ms at 50 Hz.
///
/// Pure C++ with an explicit state struct, like the controller itself.

#include <string>
#include <vector>

#include "controller/fsm_controller.h"
#include "controller/fsm_params.h"
#include "controller/speed_profile.h"

namespace hoptune::controller {

/// One tuned set per desired speed.
struct GaitLibrary {
  std::vector<double> speeds;     ///< Tuned speeds [m/s], strictly increasing.
  std::vector<FsmParams> sets;    ///< sets[i] is tuned for speeds[i].
  std::vector<std::string> names; ///< Labels of the sets ("v_1.00"), for logs.
};

/// How a set is made for a speed between two tuned speeds.
enum class GaitBlend { kInterpolate, kNearest };

/// "interpolate" or "nearest".
const char* toString(GaitBlend blend);
/// The blend named "interpolate" or "nearest"; throws ParamError naming `source`.
GaitBlend gaitBlendFromString(const std::string& name, const std::string& source);

/// Checks that `library` has at least one set, as many speeds as sets,
/// strictly increasing finite speeds, every set valid (validate()), and the
/// same switches, sample_period and link_length in every set. Throws
/// ParamError naming `source` and the set.
void validateGaitLibrary(const GaitLibrary& library, const std::string& source);

/// The set in use for one desired speed.
struct ActiveSet {
  double desired_speed = 0.0;  ///< ẋ_d of `params` [m/s].
  int lower = 0;               ///< Index of the tuned set below (or at) the speed.
  int upper = 0;               ///< Index of the tuned set above (or at) it.
  double weight = 0.0;         ///< Share of `upper` in `params`, [0, 1].
  FsmParams params;            ///< The set, xdot_d = desired_speed.
};

/// The set for desired speed `v` [m/s], inside [speeds.front(),
/// speeds.back()] (throws ParamError outside it). With kNearest, lower =
/// upper = the nearest set and weight = 0.
ActiveSet gaitSetFor(const GaitLibrary& library, double v, GaitBlend blend);

/// "v_1.00" for a tuned set, "v_1.00..v_1.25 (w = 0.4)" for a blend.
std::string activeSetLabel(const GaitLibrary& library, const ActiveSet& set);

/// A library, a profile and a blend: everything a scheduled run needs.
struct GaitSchedule {
  GaitLibrary library;
  SpeedProfile profile;
  GaitBlend blend = GaitBlend::kInterpolate;
};

/// The speed profile of `schedule` read against its library's speed range:
/// parseSpeedProfile(text, source, speeds.front(), speeds.back(), shape).
SpeedProfile profileForLibrary(const GaitLibrary& library, const std::string& text,
                               const std::string& source, ProfileShape shape);

/// Apex detection memory.
struct GaitScheduleState {
  bool rising = false;  ///< ż > 0 was seen in the current flight.
};

/// Call after each step(): true when that sample passed the flight apex
/// (see above); updates `state`.
bool passedApex(const FsmState& fsm, GaitScheduleState& state);

}  // namespace hoptune::controller
