#pragma once
/// @file
/// The Monte-Carlo basin of one Kenken gait (poincare/attractor_basin.h) as
/// `hoptune poincare --basin-starts` and a study's report phase produce it:
/// seeded random starts around the analysed section point of a gait
/// stability analysis, each iterated on the gait's stride map and
/// classified (returned, another periodic orbit, wandering, fell), then
/// written beside that analysis's stability report:
/// - basin_mc.csv (one row per start) and the basin_mc figure (.png, .svg);
/// - basin_start_<class>.json, one replayable start per outcome class
///   (`hoptune simulate --initial`);
/// - a section appended to stability.md and the key "basin_monte_carlo" in
///   stability.json.
///
/// One implementation for the command and the study, so that `hoptune
/// check` can hold a study's recorded basin to the same numbers.

#include <string>
#include <vector>

#include "controller/fsm_params.h"
#include "optimize/gait_stability.h"
#include "poincare/attractor_basin.h"
#include "poincare/map_pool.h"
#include "sim/model_params.h"

namespace hoptune::optimize {

/// The section states every Kenken basin measures its distances over: the
/// plant's positions and rates (not the hydraulics or the controller's
/// memory, which follow them within a stride).
const std::vector<std::string>& kenkenBasinDistanceStates();

/// Throws std::invalid_argument, naming `what` and the entry, unless every
/// spread state and every plot axis is a section state of the Kenken stride
/// map, the plot axes are spread states, and `options.strides` confirms
/// periods up to `options.period_max` (strides ≥ 2·period_max).
void checkKenkenBasinOptions(const poincare::AttractorBasinOptions& options,
                             const std::vector<std::string>& plot_axes, const std::string& what);

/// Runs the basin of the gait analysed in `g` (its section point and clock
/// phase) for `params` at `speed` on `model`, the map integrated at
/// `accuracy`. Parallel over the starts (OpenMP); `monitor` shows progress
/// and stops it (the result then has `stopped` set).
poincare::AttractorBasin runGaitBasin(const sim::ModelParams& model, controller::FsmParams params,
                                      double speed, double accuracy, const GaitStability& g,
                                      const poincare::AttractorBasinOptions& options,
                                      const poincare::PoolMonitor& monitor = {});

/// Writes the basin's files into `dir`, which must hold the gait's
/// stability.md and stability.json already (writeStabilityReport). Earlier
/// basin_start_*.json files are removed first. `replay_params` is the
/// parameter file the replay commands name. Returns an error message of the
/// figure (empty when it was drawn).
std::string writeGaitBasin(const poincare::AttractorBasin& basin, const sim::ModelParams& model,
                           controller::FsmParams params, double speed, double accuracy,
                           const GaitStability& g, const std::vector<std::string>& plot_axes,
                           const std::string& replay_params, const std::string& dir);

/// One line per outcome class and per periodic orbit, as the command and
/// the study print them ("returned 62 (97 %, [89, 99] %); ...").
std::string gaitBasinSummary(const poincare::AttractorBasin& basin);

}  // namespace hoptune::optimize
