#pragma once
/// @file
/// Stability of one Kenken gait (model, FSM parameter set, desired speed)
/// on the flight-apex Poincaré section: converge the gait by simulation,
/// then run the generic limit-cycle analysis (poincare.h) on the Kenken
/// stride map, and write the report (`stability.json`, `stability.md`, the
/// multiplier and decay plots, and the fixed point as a state file).
///
/// Used by `hoptune poincare`, by the stability term of a study's objective
/// (a cheap variant: no Newton, no step-size study, no decay check) and by
/// the stability report of a study's best set.

#include <string>

#include <nlohmann/json.hpp>

#include "controller/fsm_params.h"
#include "optimize/poincare.h"
#include "sim/kenken_model.h"
#include "sim/model_params.h"
#include "sim/stride_map.h"

namespace hoptune::optimize {

struct GaitStabilityOptions {
  double accuracy = 1e-9;  ///< Integrator accuracy of the map.
  int settle = 12;         ///< Apexes simulated before the analysis.
  double epsilon = 1e-5;   ///< Relative finite-difference step.
  int newton = 3;          ///< Newton iterations on P(x) − x (0: analyse the settled point).
  bool step_study = true;  ///< Second Jacobian at 10 ε.
  bool check_decay = true;
  sim::InitialCondition initial;  ///< Where the settling run starts.
};

struct GaitStability {
  bool ok = false;
  std::string failure;
  double desired_speed = 0;
  sim::SectionPoint start;  ///< The settled apex point the analysis started from.
  LimitCycleReport report;
  /// Spectral radius of the Floquet multipliers (NaN if !ok).
  double spectral_radius() const;
  /// Scaled ∞-norm of P(x) − x at the analysed point (NaN if !ok).
  double residual() const;
};

/// Never throws for a gait that falls or fails to settle: that is in
/// `failure`. Parallel over the Jacobian columns with OpenMP when called
/// outside a parallel region; serial inside one.
GaitStability analyzeGait(const sim::ModelParams& model, controller::FsmParams params,
                          double speed, const GaitStabilityOptions& options);

/// Writes stability.json, stability.md, multipliers.png, decay.png and
/// fixed_point_state.json into `dir` (created). `params_file` and
/// `model_file` only label the report.
void writeStabilityReport(const GaitStability& g, const sim::ModelParams& model,
                          const controller::FsmParams& params, const GaitStabilityOptions& options,
                          const std::string& params_file, const std::string& model_file,
                          const std::string& dir);

/// The JSON written to stability.json.
nlohmann::json stabilityJson(const GaitStability& g, const sim::ModelParams& model,
                             const std::string& params_file);

}  // namespace hoptune::optimize
