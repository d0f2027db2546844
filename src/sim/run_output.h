#pragma once
/// @file
/// What a run writes: the time series as CSV, summary.json, and PNG plots
/// laid out like the paper's Fig. 21 (gnuplot). Every file is written
/// atomically.

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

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

/// The metrics as JSON (non-finite values as null).
nlohmann::json metricsJson(const GaitMetrics& m);

/// Writes `timeseries.csv` and `summary.json` into `dir` (created if needed),
/// together or not at all (common::writeFilesTogether), and merges `extra`
/// into the summary. Returns the summary written. Throws
/// std::runtime_error ("cannot write the run's outputs: <file>: <why>").
nlohmann::json writeRunOutputs(const std::string& dir, const RunResult& result,
                               const nlohmann::json& extra = nlohmann::json::object());

/// Removes the plots a run writes (states.png, hydraulics.png,
/// stick_figures.png) from `dir`, so that a rerun without plots leaves no
/// stale picture beside its new data.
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

/// Renders `dir/timeseries.csv` into `dir/states.png` (Fig. 21 layout) and
/// `dir/hydraulics.png`. Returns false, with the reason in `error`, when
/// gnuplot is missing or fails; the run's data files are unaffected.
bool writeRunPlots(const std::string& dir, const std::string& title, std::string* error);

/// A strip of stick figures of the robot (body, leg, spring, ground reaction
/// arrow) at the sample times nearest to `times`, like the paper's Fig. 20,
/// into `png_path`. Returns false with the reason when gnuplot fails.
bool writeStickFigures(const std::string& png_path, const ModelParams& params,
                       const std::vector<Sample>& samples, const std::vector<double>& times,
                       const std::string& title, std::string* error);

}  // namespace hoptune::sim
