#pragma once
/// @file
/// Stability of one Kenken gait (model, FSM parameter set, desired speed)
/// on the flight-apex Poincaré section: converge the gait by simulation,
/// then run the generic limit-cycle analysis (poincare.h) on the Kenken
/// stride map, and write the report (`stability.json`, `stability.md`, the
/// multiplier, decay and return-map figures, and the fixed point as a state
/// file).
///
/// Used by `hoptune poincare`, by the stability term of a study's objective
/// (a cheap variant: no Newton, no step-size study, no decay check) and by
/// the stability report of a study's best set.

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/progress.h"
#include "controller/fsm_params.h"
#include "poincare/poincare.h"
#include "poincare/regression_jacobian.h"
#include "sim/kenken_model.h"
#include "sim/model_params.h"
#include "sim/stride_map.h"

namespace hoptune::optimize {

/// How a gait's multipliers are computed. kNewton: Newton on P(x) − x,
/// then a central-difference Jacobian at the point found (poincare.h).
/// kRegression: the least-squares linearization over a cloud of perturbed
/// strides (regression_jacobian.h), centred on the mean of `orbit` strides
/// after settling, for gaits whose sampled controller makes the map jump by
/// more than Newton can resolve.
enum class StabilityMethod { kNewton, kRegression };

/// "newton" or "regression": the name in study files, on the command line
/// and in reports.
const char* toString(StabilityMethod method);

/// The method named `name` ("newton", "regression"), or std::nullopt.
std::optional<StabilityMethod> parseStabilityMethod(std::string_view name);

struct GaitStabilityOptions {
  double accuracy = 1e-9;  ///< Integrator accuracy of the map.
  int settle = 12;         ///< Apexes simulated before the analysis.
  double epsilon = 1e-5;   ///< Relative finite-difference step.
  int newton = 3;          ///< Newton iterations on P(x) − x (0: analyse the settled point).
  bool step_study = true;  ///< Second Jacobian at 10 ε.
  bool check_decay = true;
  sim::InitialCondition initial;  ///< Where the settling run starts.
  StabilityMethod method = StabilityMethod::kNewton;
  int orbit = 8;  ///< Strides averaged for the regression's centre, [2, 200].
  /// Defaults for Kenken: the reduced map (regression_jacobian.h) on the
  /// body's apex state z, ẋ, φ, φ̇; the leg's joint states, the hydraulics,
  /// the rate estimates and the controller's stride memory (T_s, the
  /// lift-off values) are taken as slaved to it after one lead stride. (With
  /// T_s and the lift-off values fitted as well, the data made them nearly
  /// functions of the body state: condition number ≫ 30.) Two recorded pairs
  /// per start, 24 antithetic pairs (144 strides).
  poincare::RegressionOptions regression = kenkenRegressionDefaults();
  static poincare::RegressionOptions kenkenRegressionDefaults();
  /// Amplitude ladder of the regression (ascending; empty: only
  /// regression.amplitude). The fit is made at each amplitude in turn and the
  /// first whose fit is adequate (RegressionResult::fit_adequate) is kept, or
  /// the last. Why: the smallest cloud that rises above the gait's own jitter
  /// has the least curvature in it, and a gait that repeats to a few mm/s
  /// needs a smaller cloud than one whose strides vary by 0.1 m/s.
  std::vector<double> amplitudes;
  /// A second, larger cloud for an undecided verdict (0: off). When the kept
  /// fit is adequate but its bootstrap interval of the radius contains 1 and
  /// this is above regression.pairs, the whole ladder is run again with this
  /// many pairs and its result replaces the first. Why: the interval's width
  /// falls as 1/sqrt(pairs), so a gait near the boundary needs more data,
  /// and every other gait keeps the cheaper cloud. The price is a second
  /// look at the data: the chance of a wrong "stable" from two looks is
  /// somewhat above that of one 90 % interval.
  int pairs_undecided = 0;
  /// Stop once the analysis finds no period-one cycle, saying so: with
  /// "newton", after a fixed-point search that ends above `residual_max`
  /// (no Jacobians, multipliers or decay check); with "regression", no
  /// second cloud after a fit whose fixed point lies outside its data. A
  /// study's report sets it from stability.stop_without_cycle.
  bool stop_without_cycle = false;
  double residual_max = 1e-3;  ///< The "newton" cycle test of stop_without_cycle.
  /// Progress of the analysis's parallel loops, and the stop request
  /// (poincare::PoolMonitor). A stopped analysis returns with `stopped` set
  /// and what it had done.
  poincare::PoolMonitor monitor;
};

struct GaitStability {
  bool ok = false;
  std::string failure;
  /// A stop was requested (GaitStabilityOptions::monitor) during
  /// `stopped_phase`: the result is partial, and `report` holds what was
  /// done (the fixed-point search, when it had finished).
  bool stopped = false;
  std::string stopped_phase;
  /// GaitStabilityOptions::stop_without_cycle ended the analysis.
  bool skipped_without_cycle = false;
  double desired_speed = 0;
  sim::SectionPoint start;  ///< The settled apex point the analysis started from.
  /// With "regression", `report` holds the multipliers of the fit's block on
  /// the fitted states in `floquet`, named after them
  /// (their verdict from the bootstrap interval: stable if its upper end is
  /// below 1, unstable if its lower end is above 1, marginal otherwise) and
  /// the centre, the fitted image and the mean stride period in
  /// `fixed_point` (no Newton iterations); no step-size study or decay check.
  poincare::LimitCycleReport report;
  StabilityMethod method = StabilityMethod::kNewton;
  poincare::RegressionResult regression;  ///< Filled by kRegression.
  /// Each amplitude of the ladder tried, with the smallest explained
  /// variance over the fitted states of its fit (the last one is `regression`).
  std::vector<std::pair<double, double>> amplitude_trials;
  /// Strides the regression's clouds cost over every rung of the ladder
  /// (`regression.evaluations` counts the kept rung's only; a rung whose
  /// cloud failed counts as if each of its starts had run to the end).
  int ladder_strides = 0;
  /// The first cloud's pairs and radius interval when it was undecided and
  /// GaitStabilityOptions::pairs_undecided re-ran the ladder (first_pairs =
  /// 0: no second cloud). `ladder_strides` and `amplitude_trials` are those
  /// of the second cloud.
  int first_pairs = 0;
  double first_radius = std::nan("");
  double first_lower = std::nan("");
  double first_upper = std::nan("");
  /// Largest scaled distance of a stride of the settled orbit from its mean
  /// ("regression"): how much the gait still moves from stride to stride.
  double orbit_spread = std::nan("");
  int orbit_strides = 0;  ///< Strides of that orbit ("regression").
  /// Spectral radius of the Floquet multipliers (NaN if !ok).
  double spectral_radius() const;
  /// Scaled ∞-norm of P(x) − x at the analysed point (NaN if !ok); for
  /// "regression", of the fitted image minus the centre over the fitted states.
  double residual() const;
  /// Whether the multipliers describe a period-one cycle. "newton": the
  /// residual is at most `residual_max`. "regression": the affine fit has a
  /// fixed point inside the range of its data in every fitted state
  /// (RegressionResult::fixed_point_inside), so it holds where the cycle is.
  bool hasCycle(double residual_max) const;
  /// Empty when hasCycle(residual_max); else why there is no radius to
  /// claim: the failure, the residual ("newton"), or which of the
  /// regression's two conditions failed.
  std::string noCycleReason(double residual_max) const;
};

/// A monitor that shows an analysis's phases on `line` (with an ETA) and
/// stops it on a stop request (common::stopRequested, Ctrl-C). `line` must
/// outlive the analysis.
poincare::PoolMonitor progressMonitor(common::ProgressLine& line);

/// Never throws for a gait that falls or fails to settle: that is in
/// `failure`. Parallel over the Jacobian columns with OpenMP when called
/// outside a parallel region; serial inside one.
GaitStability analyzeGait(const sim::ModelParams& model, controller::FsmParams params,
                          double speed, const GaitStabilityOptions& options);

/// Throws std::invalid_argument, naming `what` and the entry, unless each
/// amplitude of a ladder is above the one before it.
void checkAmplitudeLadder(const std::vector<double>& amplitudes, const std::string& what);

/// Throws std::invalid_argument, naming `second` and `first`, unless
/// `pairs_undecided` is 0 (off) or above `pairs` (a positive `pairs`; 0 means
/// "twice the fitted coordinates" and is checked when the fit is made).
void checkSecondCloud(int pairs, int pairs_undecided, const std::string& first,
                      const std::string& second);

/// The regression branch of analyzeGait on any return map: from the settled
/// point `settled`, average an orbit of `options.orbit` strides and fit the
/// map around its mean (up the amplitude ladder, if one is given). Throws
/// std::invalid_argument for invalid options; a failed stride is in
/// `failure`.
GaitStability analyzeOrbitByRegression(poincare::MapPool& pool, const ::Eigen::VectorXd& settled,
                                       const GaitStabilityOptions& options);

/// Writes stability.json, stability.md, the multipliers, decay and
/// return_map figures (poincare_plots.h: .png, .svg, .gp, .dat) and
/// fixed_point_state.json into `dir` (created). `params_file` and
/// `model_file` only label the report. `extra` is merged into
/// stability.json (`hoptune poincare` records its command line, model and
/// git revision there).
void writeStabilityReport(const GaitStability& g, const sim::ModelParams& model,
                          const controller::FsmParams& params, const GaitStabilityOptions& options,
                          const std::string& params_file, const std::string& model_file,
                          const std::string& dir,
                          const nlohmann::json& extra = nlohmann::json::object());

/// The section point `p` with its state replaced by `x` (coordinates of the
/// stride map), as a state file that `hoptune simulate --initial` reads:
/// the plant state, the controller's memory and its clock phase. `params`
/// carries the desired speed.
void saveSectionState(const sim::ModelParams& model, const controller::FsmParams& params,
                      double accuracy, sim::SectionPoint p, const ::Eigen::VectorXd& x,
                      const std::string& path);

/// The text of stability.md. A Newton analysis without a fixed point (the
/// residual above 1e-3) gets no verdict and no decay check: it says how far
/// the last point still moves, and which states move most.
std::string stabilityMarkdown(const GaitStability& g, const GaitStabilityOptions& options,
                              const std::string& params_file, const std::string& model_file);

/// The JSON written to stability.json.
nlohmann::json stabilityJson(const GaitStability& g, const sim::ModelParams& model,
                             const std::string& params_file);

}  // namespace hoptune::optimize
