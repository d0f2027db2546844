#include "controller/gait_schedule.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/exact_number.h"

namespace hoptune::controller {
namespace {

std::string g(double v) { return common::formatExactG(v); }

/// The fields that must agree across a library: the switches, and the two
/// that the validity checks of the other fields depend on.
bool structural(const FsmParamField& field) {
  const std::string key = field.key;
  return isSwitch(field) || key == "sample_period" || key == "link_length";
}

/// (1 − w) x + w y, exactly x when x = y, and within [min, max] of x, y.
double mix(double x, double y, double w) {
  if (x == y) return x;
  return std::clamp((1.0 - w) * x + w * y, std::min(x, y), std::max(x, y));
}

std::string setName(const GaitLibrary& library, size_t i) {
  return i < library.names.size() ? library.names[i] : "set " + std::to_string(i);
}

}  // namespace

const char* toString(GaitBlend blend) {
  return blend == GaitBlend::kNearest ? "nearest" : "interpolate";
}

GaitBlend gaitBlendFromString(const std::string& name, const std::string& source) {
  if (name == "interpolate") return GaitBlend::kInterpolate;
  if (name == "nearest") return GaitBlend::kNearest;
  throw ParamError(source + ": '" + name + "' is not a blend (interpolate or nearest)");
}

void validateGaitLibrary(const GaitLibrary& library, const std::string& source) {
  if (library.sets.empty()) throw ParamError(source + ": the gait library has no tuned set");
  if (library.speeds.size() != library.sets.size())
    throw ParamError(source + ": " + std::to_string(library.speeds.size()) + " speeds for " +
                     std::to_string(library.sets.size()) + " sets");
  for (size_t i = 0; i < library.sets.size(); ++i) {
    const std::string name = source + " (" + setName(library, i) + ")";
    if (!std::isfinite(library.speeds[i]))
      throw ParamError(name + ": speed " + g(library.speeds[i]) + " is not finite");
    if (i > 0 && !(library.speeds[i] > library.speeds[i - 1]))
      throw ParamError(name + ": speed " + g(library.speeds[i]) + " m/s does not increase (the "
                       "previous set's is " + g(library.speeds[i - 1]) + " m/s)");
    validate(library.sets[i], name);
    for (const FsmParamField& field : kFsmParamFields) {
      if (!structural(field)) continue;
      const double first = library.sets[0].*(field.member);
      const double here = library.sets[i].*(field.member);
      if (here != first)
        throw ParamError(name + ": key '" + field.key + "' = " + g(here) + " differs from " +
                         setName(library, 0) + "'s " + g(first) +
                         "; every set of a library must have the same switches, sample_period "
                         "and link_length");
    }
  }
}

ActiveSet gaitSetFor(const GaitLibrary& library, double v, GaitBlend blend) {
  const std::vector<double>& s = library.speeds;
  if (s.empty() || !(v >= s.front() && v <= s.back()))
    throw ParamError("gait library: desired speed " + g(v) + " m/s is outside its range [" +
                     (s.empty() ? std::string("empty") : g(s.front()) + ", " + g(s.back())) +
                     "] m/s");
  ActiveSet a;
  a.desired_speed = v;
  int i = 0;
  while (i + 1 < static_cast<int>(s.size()) && v > s[i + 1]) ++i;
  const int j = std::min(i + 1, static_cast<int>(s.size()) - 1);
  const double w = j == i ? 0.0 : (v - s[i]) / (s[j] - s[i]);
  if (blend == GaitBlend::kNearest) {
    a.lower = a.upper = w > 0.5 ? j : i;
    a.params = library.sets[a.lower];
  } else {
    a.lower = i;
    a.upper = j;
    a.weight = w;
    a.params = library.sets[i];
    const FsmParams& b = library.sets[j];
    // Every numeric field. Equal values stay as they are (so the structural
    // fields do), and a blend is kept within its two ends: in floating point
    // (1 − w) a + w b can round to just outside [a, b] (0.01 blended with
    // 0.01 gave 0.010000000000000002, above i1_max's range), and the
    // validity argument of the header needs every value inside it.
    for (const FsmParamField& field : kFsmParamFields)
      a.params.*(field.member) = mix(library.sets[i].*(field.member), b.*(field.member), w);
  }
  a.params.xdot_d = v;
  return a;
}

std::string activeSetLabel(const GaitLibrary& library, const ActiveSet& set) {
  const std::string lower = setName(library, set.lower);
  if (set.lower == set.upper || set.weight == 0.0) return lower;
  if (set.weight == 1.0) return setName(library, set.upper);
  char w[32];
  std::snprintf(w, sizeof w, "%.3f", set.weight);
  return lower + ".." + setName(library, set.upper) + " (w = " + w + ")";
}

SpeedProfile profileForLibrary(const GaitLibrary& library, const std::string& text,
                               const std::string& source, ProfileShape shape) {
  if (library.speeds.empty()) throw ProfileError(source + ": the gait library has no tuned set");
  return parseSpeedProfile(text, source, library.speeds.front(), library.speeds.back(), shape);
}

bool passedApex(const FsmState& fsm, GaitScheduleState& state) {
  if (fsm.phase != Phase::kSwing) {
    state.rising = false;
    return false;
  }
  if (fsm.estimator.rate.z > 0.0) {
    state.rising = true;
    return false;
  }
  const bool apex = state.rising;
  state.rising = false;
  return apex;
}

}  // namespace hoptune::controller
