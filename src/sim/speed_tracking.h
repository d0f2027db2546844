#pragma once
/// @file
/// How a speed-scheduled run followed its profile (controller/gait_schedule.h):
/// one row per hop (its time, the profile's desired speed at the middle of
/// the hop, the ẋ_d of the set its stance ran, the measured hop speed, and
/// which set or blend that was), the tracking error per profile segment, and
/// whether the run fell. Analysis only; the writers below make the table
/// (CSV, markdown), the summary line and the figure of desired against
/// measured speed (docs/plots.md).

#include <string>
#include <vector>

#include "controller/speed_profile.h"
#include "sim/fsm_source.h"
#include "sim/simulation.h"

namespace hoptune::sim {

/// One complete hop, touchdown to next touchdown.
struct TrackedHop {
  double touchdown = 0;       ///< [s]
  double next_touchdown = 0;  ///< [s]
  double desired_speed = 0;   ///< Profile at the middle of the hop [m/s].
  double commanded_speed = 0; ///< ẋ_d of the set in use at touchdown [m/s].
  double measured_speed = 0;  ///< Hip travel / hop period [m/s].
  std::string set;            ///< Label of that set (activeSetLabel).
  int segment = 0;            ///< Profile segment of the hop's middle.
};

/// Tracking over one profile segment [start, end).
struct SegmentTracking {
  double start = 0, end = 0;            ///< [s]; end = the run's end for the last.
  double speed_from = 0, speed_to = 0;  ///< Profile at start and at end [m/s].
  int hops = 0;                          ///< Hops whose middle lies in it.
  double rms_error = 0;   ///< RMS of measured − desired over them [m/s]; NaN without hops.
  double mean_error = 0;  ///< Mean of measured − desired [m/s]; NaN without hops.
};

struct SpeedTracking {
  std::vector<TrackedHop> hops;
  std::vector<SegmentTracking> segments;
  int switches = 0;             ///< Set changes at apexes (the initial set not counted).
  bool fell = false;
  std::string end_detail;       ///< Why the run ended, when it fell.
  double end_time = 0;          ///< Simulated time [s].
  double desired_at_end = 0;    ///< Profile at end_time [m/s].
  std::string set_at_end;       ///< The set in use when the run ended.
  double worstSegmentRms() const;  ///< Over segments with hops; NaN if none.
};

/// The tracking of a run whose FsmSource used `switches` under `profile`.
SpeedTracking trackSpeed(const RunSummary& run, const controller::SpeedProfile& profile,
                         const std::vector<ScheduleSwitch>& switches);

/// One CSV row per hop: hop, touchdown_s, next_touchdown_s,
/// desired_speed_mps, commanded_speed_mps, measured_speed_mps, error_mps,
/// segment, set.
std::string trackingCsv(const SpeedTracking& tracking);

/// The summary line: "no fall in 30 s, 62 hops, 24 set changes; tracking
/// RMS per segment: 0-4 s 0.041, ... m/s", or where and in which set it fell.
std::string trackingSummaryLine(const SpeedTracking& tracking);

/// Markdown: `heading` (a title and the command), the summary line, the
/// segment table and the hop table.
std::string trackingMarkdown(const SpeedTracking& tracking, const std::string& heading);

/// Writes transition.{csv,md} and the figure `transition` (desired profile,
/// commanded ẋ_d, measured hop speeds against time; PNG and SVG) into
/// `dir`. Returns "" or why the figure could not be made (the tables are
/// written either way; throws only when they cannot be written).
std::string writeTrackingOutputs(const std::string& dir, const SpeedTracking& tracking,
                                 const controller::SpeedProfile& profile,
                                 const std::string& title, const std::string& heading);

/// Removes what writeTrackingOutputs() writes from `dir` (a run without a
/// schedule into a folder that held one).
void removeTrackingOutputs(const std::string& dir);

}  // namespace hoptune::sim
