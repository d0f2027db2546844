#pragma once
/// @file
/// A desired-speed profile over time: the ẋ_d a speed-scheduled gait is asked
/// to follow, given as breakpoints "t0:v0,t1:v1,..." (time [s] : desired
/// forward speed [m/s]), as `hoptune simulate --speed-profile` and a gait
/// library's acceptance run take it.
///
/// Between breakpoints the profile is a linear ramp (the default, ProfileShape::
/// kRamp: the gait is asked for a little more speed every hop) or a step
/// (kStep: the speed of the last breakpoint at or before t, held until the
/// next). Before the first breakpoint (t = 0) and after the last one the
/// profile holds the nearest breakpoint's speed.
///
/// Pure C++ (no simulator, no I/O): the robot can follow the same profile.

#include <stdexcept>
#include <string>
#include <vector>

namespace hoptune::controller {

/// How the profile goes from one breakpoint to the next.
enum class ProfileShape { kRamp, kStep };

/// One breakpoint of a profile.
struct SpeedBreakpoint {
  double time = 0.0;   ///< [s], ≥ 0, strictly increasing along a profile.
  double speed = 0.0;  ///< Desired forward speed ẋ_d from `time` on [m/s].
};

/// A profile that cannot be used; what() names the source (a flag or a
/// file key), the entry, the value and the valid range.
class ProfileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SpeedProfile {
  std::vector<SpeedBreakpoint> points;  ///< At least one; the first at t = 0.
  ProfileShape shape = ProfileShape::kRamp;

  /// The desired speed at time t [m/s].
  double at(double t) const;
  /// The index of the segment that holds t: k for t in [t_k, t_{k+1}), the
  /// last breakpoint's index from its time on, 0 before t = 0.
  int segment(double t) const;
};

/// Parses "t0:v0,t1:v1,..." strictly: each entry is two plain decimal
/// numbers separated by ':' (spaces around them allowed), entries by ','; the
/// first time is 0, times increase strictly and are finite, at most
/// `max_time` [s]; every speed lies in [min_speed, max_speed] [m/s]. Throws
/// ProfileError, naming `source`, the entry (1-based), its text, the value
/// and the valid range.
SpeedProfile parseSpeedProfile(const std::string& text, const std::string& source,
                               double min_speed, double max_speed,
                               ProfileShape shape = ProfileShape::kRamp,
                               double max_time = 3600.0);

/// The profile as "t0:v0,t1:v1,..." with the shortest round-trip digits
/// (parseSpeedProfile reads it back to the same breakpoints).
std::string toString(const SpeedProfile& profile);

/// "ramp" or "step".
const char* toString(ProfileShape shape);
/// The shape named "ramp" or "step"; throws ProfileError naming `source`.
ProfileShape profileShapeFromString(const std::string& name, const std::string& source);

}  // namespace hoptune::controller
