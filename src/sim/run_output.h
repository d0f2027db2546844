#pragma once
/// @file
/// What a run writes: the time series as CSV, summary.json, and its figures
/// (common/gnuplot.h: PNG and SVG beside the kept script and data): the
/// states laid out like the paper's Fig. 21, the hydraulics, the speed per
/// hop, the pitch phase portrait and a stick-figure strip. Every file is
/// written atomically.

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/gnuplot.h"
#include "sim/animation_page.h"
#include "sim/gait_metrics.h"
#include "sim/simulation.h"

namespace hoptune::sim {

/// The CSV header and rows (SI units, one row per sample).
std::string timeSeriesCsv(const std::vector<Sample>& samples);

/// The same time series by column: each CSV header name, in the CSV's
/// order, with its value at every sample (the Python module's arrays).
std::vector<std::pair<std::string, std::vector<double>>> timeSeriesColumns(
    const std::vector<Sample>& samples);

/// summary.json content: duration, end reason, integrator counters, wall
/// time, realtime factor, and the per_hop array.
nlohmann::json summaryJson(const RunSummary& summary);

/// The "disturbances" array of summary.json (only a disturbed run has one):
/// per entry its text (sim/disturbance.h), its kind, and for a push the
/// trigger, whether it was applied, the start and end samples [s], the
/// samples held, the held force [N] and the impulse delivered ∫F dt [N·s].
nlohmann::json disturbancesJson(const std::vector<AppliedDisturbance>& applied);

/// The metrics as JSON (non-finite values as null).
nlohmann::json metricsJson(const GaitMetrics& m);

/// Writes `timeseries.csv` and `summary.json` into `dir` (created if needed),
/// together or not at all (common::writeFilesTogether), and merges `extra`
/// into the summary. Returns the summary written. Throws
/// std::runtime_error ("cannot write the run's outputs: <file>: <why>").
nlohmann::json writeRunOutputs(const std::string& dir, const RunResult& result,
                               const nlohmann::json& extra = nlohmann::json::object());

/// Removes every figure a run writes (runFigureStems() and stick_figures,
/// each with its .png, .svg, .gp and .dat) from `dir`, so that a rerun
/// without plots leaves no stale picture beside its new data.
void removeRunPlots(const std::string& dir);

/// Removes the gait viewer's files (animation.html, animation.gif) from
/// `dir`, so that a rerun without --animate leaves no stale animation.
void removeRunAnimation(const std::string& dir);

/// The gait viewer of a run: `dir/animation.html` (sim/animation_page.h,
/// written atomically, frames at most kAnimationFrameRate per second of
/// simulated time) and `dir/animation.gif` (sim/animation_gif.h). Throws
/// std::runtime_error when the page cannot be written; returns false, with
/// the reason in `error`, when only the GIF failed (gnuplot missing).
bool writeRunAnimation(const std::string& dir, const KenkenModel& model,
                       const std::vector<Sample>& samples, const AnimationInfo& info,
                       std::string* error);

/// What the plots of a run show beyond its samples.
struct RunPlotInfo {
  std::string title;
  /// ẋ_d of an FSM run, drawn as the reference line of the speed panels;
  /// NaN for a run without one (open loop).
  double desired_speed = std::numeric_limits<double>::quiet_NaN();
};

/// The stance phases of a run, [touchdown, lift-off] in s, from the foot
/// switch of the samples (a stance still on at the end closes at the last
/// sample). The run plots shade them.
std::vector<std::pair<double, double>> stanceIntervals(const std::vector<Sample>& samples);

/// The stems of the figures writeRunPlots() makes, in that order: states
/// (Fig. 21 layout), hydraulics, speed_per_hop, phase_portrait.
const std::vector<std::string>& runFigureStems();

/// The figures of a run (pure; common/gnuplot.h), reading `timeseries.csv`
/// (timeSeriesCsv) from their folder:
/// - states: the body and leg states and the currents against time, one
///   panel each with its unit, every time axis labelled "time t (s)", the
///   key outside the plot on the right, stance phases shaded, each applied
///   push's start as a red vertical line, and the desired speed as a dashed
///   line on the ẋ panel;
/// - hydraulics: chamber pressures, actuator forces, ground reaction force
///   and energies, laid out the same way;
/// - speed_per_hop: each hop's forward speed (hop travel / period, its own
///   .dat) against the hop number, with the desired speed; left out when the
///   run has no complete hop;
/// - phase_portrait: body pitch rate φ̇ against pitch φ (docs/conventions.md),
///   flight and stance in two colours, start and end marked.
std::vector<common::Figure> runFigures(const RunResult& result, const RunPlotInfo& info);

/// Writes runFigures() into `dir` (which holds the run's timeseries.csv).
/// Returns false, with the reasons in `error`, when gnuplot is missing or
/// fails for any figure; the run's data files are unaffected.
bool writeRunPlots(const std::string& dir, const RunResult& result, const RunPlotInfo& info,
                   std::string* error);

/// A stick-figure strip of the robot like the paper's Fig. 20 (pure): the
/// samples nearest to `times`, each drawn at its place in the one world frame
/// W (x advancing with the robot; KenkenModel::linkPoints), over the ground
/// line, later snapshots darker, each labelled with its time. Its key names
/// the marks: body, leg with joint dots (hip, knee, ankle, toe, heel), leg
/// spring, ground reaction force arrow (1 mm per 4 N), ground. Stem
/// `stick_figures`; its .dat has one index per mark kind (body, leg, spring,
/// force, labels), one block per snapshot. Throws std::invalid_argument
/// without samples or times.
common::Figure stickFigure(const KenkenModel& model, const std::vector<Sample>& samples,
                           const std::vector<double>& times, const std::string& title);

/// Writes stickFigure() into `dir`. Returns false with the reason when there
/// is nothing to draw or gnuplot fails.
bool writeStickFigures(const std::string& dir, const KenkenModel& model,
                       const std::vector<Sample>& samples, const std::vector<double>& times,
                       const std::string& title, std::string* error);

}  // namespace hoptune::sim
