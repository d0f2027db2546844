#include "robot/hardware_limits.h"

#include <cmath>
#include <optional>
#include <string_view>

#include "common/exact_number.h"
#include "controller/four_bar.h"

namespace hoptune::robot {

static_assert(sizeof(HardwareLimits) == kHardwareLimitFields.size() * sizeof(double),
              "each HardwareLimits field needs an entry in kHardwareLimitFields");

namespace {

constexpr bool sameKey(const char* a, const char* b) {
  for (; *a != '\0' && *a == *b; ++a, ++b) {
  }
  return *a == *b;
}

constexpr bool sidesFollowTheFields() {
  for (std::size_t i = 0; i < kHardwareLimitFields.size(); ++i) {
    if (!sameKey(kHardwareLimitFields[i].key, kHardwareLimitSides[i].key)) return false;
  }
  return true;
}

static_assert(kHardwareLimitSides.size() == kHardwareLimitFields.size() && sidesFollowTheFields(),
              "kHardwareLimitSides must name the records of kHardwareLimitFields in their order");

const controller::FsmParamField& paramField(std::string_view key) {
  if (const controller::FsmParamField* field = controller::findFsmParamField(key)) return *field;
  throw controller::ParamError("internal: no FsmParams field '" + std::string(key) + "'");
}

std::string range(double low, double high, const char* unit) {
  return common::intervalText(low, high, common::Ends::kClosed, common::formatExact) + " " + unit;
}

// Refuses the limit `key` of `source` with the reason `why`.
[[noreturn]] void refuseLimit(const std::string& source, const char* key, double value,
                              const std::string& why) {
  throw controller::ParamError(source + ": hardware limit '" + key + "': value " + common::formatExact(value) + " " +
                   why);
}

// Refuses the parameter `key` unless it lies in the hardware range from low
// to high with `ends` (NaN fails); `limit` says where the range comes from.
void requireParam(const std::string& source, const controller::FsmParams& params, const char* key,
                  double low, double high, const std::string& limit,
                  common::Ends ends = common::Ends::kClosed) {
  const controller::FsmParamField& field = paramField(key);
  const double value = params.*(field.member);
  if (common::inInterval(value, low, high, ends)) return;
  throw controller::ParamError(source + ": field '" + key + "': value " +
                               common::formatExact(value) + " is outside the hardware range " +
                               common::intervalText(low, high, ends, common::formatExact) + " " +
                               field.unit + " (" + limit + ")");
}

// The sentence of the reference that states a limit's side.
const char* referenceSideText(LimitSide side) {
  switch (side) {
    case LimitSide::kUpper:
      return " Upper bound: a hardware file may set it lower than the robot limits file, never "
             "higher.";
    case LimitSide::kLower:
      return " Lower bound: a hardware file may set it higher than the robot limits file, never "
             "lower.";
    case LimitSide::kExact: return " A hardware file must give the robot limits file's value.";
  }
  return "";
}

}  // namespace

void validateLimits(const HardwareLimits& limits, const std::string& source) {
  for (const HardwareLimitField& field : kHardwareLimitFields) {
    const double value = limits.*(field.member);
    if (!std::isfinite(value)) {
      refuseLimit(source, field.key, value,
                  "is not a finite number (limits from the model file are filled in by "
                  "hoptune export)");
    }
  }
  if (const HardwareLimitField* field = common::firstOutOfRange(kHardwareLimitFields, limits)) {
    refuseLimit(source, field->key, limits.*(field->member),
                "is outside " + common::rangeText(*field, common::formatExact));
  }
  const struct {
    const char* low_key;
    double low;
    const char* high_key;
    double high;
  } pairs[] = {
      {"hip_min", limits.hip_min, "hip_max", limits.hip_max},
      {"knee_min", limits.knee_min, "knee_max", limits.knee_max},
      {"ankle_min", limits.ankle_min, "ankle_max", limits.ankle_max},
      {"leg_length_min", limits.leg_length_min, "leg_length_max", limits.leg_length_max},
      {"leg_angle_min", limits.leg_angle_min, "leg_angle_max", limits.leg_angle_max},
      {"rate_cutoff_min", limits.rate_cutoff_min, "rate_cutoff_max", limits.rate_cutoff_max},
      {"z_min", limits.z_min, "z_max", limits.z_max},
  };
  for (const auto& pair : pairs) {
    if (!(pair.low < pair.high)) {
      refuseLimit(source, pair.low_key, pair.low,
                  "is not below " + std::string(pair.high_key) + " = " + common::formatExact(pair.high));
    }
  }
  const double nyquist = 0.5 / limits.loop_period;
  if (!(limits.rate_cutoff_max < nyquist)) {
    refuseLimit(
        source, "rate_cutoff_max", limits.rate_cutoff_max,
        "is not below the Nyquist frequency 1/(2 loop_period) = " + common::formatExact(nyquist) + " Hz");
  }
}

void validateForHardware(const controller::FsmParams& params, const HardwareLimits& limits,
                         const std::string& source) {
  validate(params, source);
  validateLimits(limits, source);
  const HardwareLimits& l = limits;
  // Current limits: the FSM saturates to i1_max, i2_max, which the valves
  // must be rated for; the EXTEND thrust i_c passes through that saturation.
  for (const char* key : {"i1_max", "i2_max"}) {
    requireParam(source, params, key, 0.0, l.current_max,
                 "limit current_max; zero would disable the valve", common::Ends::kOpenMin);
  }
  requireParam(source, params, "i_c", 0.0, params.i2_max, "at most i2_max");
  // Leg lengths within what the knee stops allow.
  for (const char* key : {"r_max", "r_0", "r_ret"}) {
    requireParam(source, params, key, l.leg_length_min, l.leg_length_max,
                 "limits leg_length_min, leg_length_max");
  }
  // Touchdown-angle bias, and every leg of the (r, θ) box reachable within
  // the hip and knee stops. The hip angle of the IK is not monotonic in r
  // (its knee term peaks at q2 = −2π/3), so the box is sampled densely.
  requireParam(source, params, "theta_b", l.leg_angle_min, l.leg_angle_max,
               "limits leg_angle_min, leg_angle_max");
  constexpr int kLengthSamples = 256;
  for (int i = 0; i <= kLengthSamples; ++i) {
    const double r = l.leg_length_min + (l.leg_length_max - l.leg_length_min) * i / kLengthSamples;
    for (const double theta : {l.leg_angle_min, l.leg_angle_max}) {
      const std::optional<controller::LegJoints> q =
          idealInverseKinematics(controller::VirtualLeg{r, theta}, params.link_length);
      const bool reachable = q && q->q1 >= l.hip_min && q->q1 <= l.hip_max &&
                             q->q2 >= l.knee_min - 1e-9 && q->q2 <= l.knee_max + 1e-9;
      if (!reachable) {
        throw controller::ParamError(
            source + ": leg angle range " + range(l.leg_angle_min, l.leg_angle_max, "rad") +
            " at leg length " + common::formatExact(r) +
            " m is not reachable within the hip stops " + range(l.hip_min, l.hip_max, "rad") +
            " and knee stops " + range(l.knee_min, l.knee_max, "rad") + " with link_length " +
            common::formatExact(params.link_length) + " m");
      }
    }
  }
  // Gain bounds.
  for (const char* key : {"k_p", "k_1", "k_2"}) {
    requireParam(source, params, key, 0.0, l.position_gain_max, "limit position_gain_max");
  }
  requireParam(source, params, "k_d", 0.0, l.rate_gain_max, "limit rate_gain_max");
  requireParam(source, params, "k_f", 0.0, l.speed_gain_max, "limit speed_gain_max");
  // Rate estimator of the 2 kHz loop.
  requireParam(source, params, "sample_period", l.loop_period, l.loop_period,
               "must equal loop_period: the rate estimator assumes the loop's period");
  requireParam(source, params, "rate_cutoff_frequency", l.rate_cutoff_min, l.rate_cutoff_max,
               "limits rate_cutoff_min, rate_cutoff_max");
  // Fall detection stays switched on.
  requireParam(source, params, "fall_z_min", l.fall_z_min_floor, paramField("fall_z_min").max,
               "limit fall_z_min_floor");
  requireParam(source, params, "fall_phi_max", paramField("fall_phi_max").min,
               l.fall_phi_max_ceiling, "limit fall_phi_max_ceiling");
}

const char* sideText(LimitSide side) {
  switch (side) {
    case LimitSide::kUpper: return "an upper bound, it may only be lower";
    case LimitSide::kLower: return "a lower bound, it may only be higher";
    case LimitSide::kExact: return "a property of the robot, it must be equal";
  }
  return "?";
}

HardwareLimits stricterLimits(const HardwareLimits& file, const std::string& file_source,
                              const HardwareLimits& robot, const std::string& robot_source) {
  HardwareLimits stricter = robot;
  for (std::size_t i = 0; i < kHardwareLimitFields.size(); ++i) {
    const HardwareLimitField& field = kHardwareLimitFields[i];
    const LimitSide side = kHardwareLimitSides[i].side;
    const double mine = file.*(field.member);
    const double theirs = robot.*(field.member);
    const bool weaker = side == LimitSide::kUpper   ? !(mine <= theirs)
                        : side == LimitSide::kLower ? !(mine >= theirs)
                                                    : !(mine == theirs);
    if (weaker) {
      throw controller::ParamError(
          file_source + ": hardware limit '" + field.key + "': value " +
          common::formatExact(mine) + " " + field.unit + " is weaker than the robot's " +
          common::formatExact(theirs) + " " + field.unit + " (" + robot_source + "; " +
          sideText(side) + ")");
    }
    stricter.*(field.member) = mine;  // at least as strict as the robot's
  }
  return stricter;
}

std::vector<common::ReferenceRow> hardwareLimitsReference() {
  std::vector<common::ReferenceRow> rows;
  common::appendReferenceRows(rows, kHardwareLimitFields, HardwareLimits{}, "",
                              common::formatExact);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].doc += referenceSideText(kHardwareLimitSides[i].side);
  }
  return rows;
}

}  // namespace hoptune::robot
