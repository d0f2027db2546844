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

#include <cmath>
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

/// The gait's own stride-to-stride excursion: the map iterated
/// `kEnvelopeStrides` times from the analysed section point without any
/// offset, and the largest scaled distance (over the basin's distance
/// states) of those iterates from it. A gait whose strides jitter (the
/// 0.5 ms control sampling makes the stride map slightly noisy) never comes
/// closer than this to its own section point, so a "returned" tolerance
/// below it classifies every start as wandering.
inline constexpr int kEnvelopeStrides = 8;

/// A basin with the tolerance it was classified with.
struct GaitBasin {
  poincare::AttractorBasin basin;  ///< basin.options.return_tolerance is the one used.
  double requested_tolerance = 0;  ///< The tolerance asked for.
  double envelope_margin = 0;      ///< 0: the requested tolerance was used as is.
  /// The gait's own excursion (NaN when envelope_margin is 0, or when an
  /// unperturbed stride failed: `envelope_failure`).
  double envelope = NAN;
  std::string envelope_failure;
};

/// Runs the basin of the gait analysed in `g` (its section point and clock
/// phase) for `params` at `speed` on `model`, the map integrated at
/// `accuracy`. With `envelope_margin` > 0 the returned tolerance is raised
/// to envelope_margin × the gait's own excursion when that is larger, so
/// that "returned" means "back within the gait's own stride-to-stride
/// variation". Parallel over the starts (OpenMP); `monitor` shows progress
/// and stops it (the basin then has `stopped` set).
GaitBasin runGaitBasin(const sim::ModelParams& model, controller::FsmParams params, double speed,
                       double accuracy, const GaitStability& g,
                       const poincare::AttractorBasinOptions& options, double envelope_margin = 0,
                       const poincare::PoolMonitor& monitor = {});

/// Writes the basin's files into `dir`, which must hold the gait's
/// stability.md and stability.json already (writeStabilityReport). Earlier
/// basin_start_*.json files are removed first. `replay_params` is the
/// parameter file the replay commands name. Returns an error message of the
/// figure (empty when it was drawn).
std::string writeGaitBasin(const GaitBasin& basin, const sim::ModelParams& model,
                           controller::FsmParams params, double speed, double accuracy,
                           const GaitStability& g, const std::vector<std::string>& plot_axes,
                           const std::string& replay_params, const std::string& dir);

/// One line per outcome class and per periodic orbit, as the command and
/// the study print them ("returned 62 (97 %, [89, 99] %); ...").
std::string gaitBasinSummary(const GaitBasin& basin);

}  // namespace hoptune::optimize
