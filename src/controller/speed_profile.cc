#include "controller/speed_profile.h"

#include <cmath>

#include "common/exact_number.h"

namespace hoptune::controller {
namespace {

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::string g(double v) { return common::formatExactG(v); }

/// Entry `index` (1-based) of `source`, with its text, for messages.
std::string entryName(const std::string& source, size_t index, const std::string& entry) {
  return source + ": entry " + std::to_string(index) + " '" + entry + "'";
}

/// Reads one "t:v" entry into `p`; throws naming the entry.
SpeedBreakpoint readEntry(const std::string& entry, const std::string& name) {
  const auto colon = entry.find(':');
  if (colon == std::string::npos || entry.find(':', colon + 1) != std::string::npos)
    throw ProfileError(name + " is not time:speed (one ':', e.g. 4:1.0)");
  SpeedBreakpoint p;
  const std::string t = trimmed(entry.substr(0, colon));
  const std::string v = trimmed(entry.substr(colon + 1));
  if (!common::parseExact(t, p.time) || !std::isfinite(p.time))
    throw ProfileError(name + ": time '" + t + "' is not a finite decimal number [s]");
  if (!common::parseExact(v, p.speed) || !std::isfinite(p.speed))
    throw ProfileError(name + ": speed '" + v + "' is not a finite decimal number [m/s]");
  return p;
}

}  // namespace

double SpeedProfile::at(double t) const {
  const int k = segment(t);
  const SpeedBreakpoint& a = points[k];
  if (shape == ProfileShape::kStep || k + 1 >= static_cast<int>(points.size()) || t <= a.time)
    return a.speed;
  const SpeedBreakpoint& b = points[k + 1];
  const double w = (t - a.time) / (b.time - a.time);
  return a.speed + w * (b.speed - a.speed);
}

int SpeedProfile::segment(double t) const {
  int k = 0;
  while (k + 1 < static_cast<int>(points.size()) && t >= points[k + 1].time) ++k;
  return k;
}

SpeedProfile parseSpeedProfile(const std::string& text, const std::string& source,
                               double min_speed, double max_speed, ProfileShape shape,
                               double max_time) {
  SpeedProfile profile;
  profile.shape = shape;
  if (trimmed(text).empty())
    throw ProfileError(source + ": empty; expected time:speed entries such as 0:0,4:1.0");
  size_t start = 0;
  for (size_t index = 1;; ++index) {
    const size_t comma = text.find(',', start);
    const std::string entry =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::string name = entryName(source, index, entry);
    const SpeedBreakpoint p = readEntry(entry, name);
    if (index == 1 && p.time != 0.0)
      throw ProfileError(name + ": the first time is " + g(p.time) + " s; it must be 0");
    if (index > 1 && !(p.time > profile.points.back().time))
      throw ProfileError(name + ": time " + g(p.time) + " s does not increase (the previous is " +
                         g(profile.points.back().time) + " s)");
    if (p.time > max_time)
      throw ProfileError(name + ": time " + g(p.time) + " s is outside the valid range [0, " +
                         g(max_time) + "] s");
    if (!(p.speed >= min_speed && p.speed <= max_speed))
      throw ProfileError(name + ": speed " + g(p.speed) + " m/s is outside the valid range [" +
                         g(min_speed) + ", " + g(max_speed) + "] m/s");
    profile.points.push_back(p);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return profile;
}

std::string toString(const SpeedProfile& profile) {
  std::string s;
  for (const SpeedBreakpoint& p : profile.points)
    s += (s.empty() ? "" : ",") + g(p.time) + ":" + g(p.speed);
  return s;
}

const char* toString(ProfileShape shape) { return shape == ProfileShape::kStep ? "step" : "ramp"; }

ProfileShape profileShapeFromString(const std::string& name, const std::string& source) {
  if (name == "ramp") return ProfileShape::kRamp;
  if (name == "step") return ProfileShape::kStep;
  throw ProfileError(source + ": '" + name + "' is not a profile shape (ramp or step)");
}

}  // namespace hoptune::controller
