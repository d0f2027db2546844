#pragma once
/// @file
/// Scores FSM parameter sets for a study: each candidate is simulated in
/// every scenario (desired speed × ensemble member), its gait metrics become
/// the weighted objective terms and the constraints of the study, and the
/// scenarios are reduced (mean or worst) to one cost per candidate.
///
/// The evaluation of a batch is parallel with OpenMP over all
/// (candidate, scenario) pairs. Every pair builds its own Simbody system and
/// controller state; the study and the scenario models are immutable and
/// shared. A pair's result depends only on the parameter set and the
/// scenario, so a batch gives the same numbers on any number of threads.
///
/// Nothing escapes: a candidate that falls, produces NaN, makes the
/// integrator fail or is rejected by the parameter validation is scored
/// with the fall penalty and its reason is recorded.

#include <functional>
#include <string>
#include <vector>

#include "controller/fsm_params.h"
#include "optimize/study.h"
#include "sim/gait_metrics.h"
#include "sim/model_params.h"

namespace hoptune::optimize {

/// One simulated situation: a desired speed on one model and initial
/// condition, perhaps disturbed.
struct Scenario {
  double speed = 0;
  /// Ensemble member (0 = nominal if included); −1 − k for the study's
  /// disturbance k.
  int member = 0;
  sim::ModelParams model;
  sim::InitialCondition initial;
  std::string label;            ///< e.g. "v=1.00 m3", "v=1.00 push:t=6,jx=2.5,..."
  /// The run's pushes and ground steps (sim/disturbance.h); empty for an
  /// ensemble member.
  std::vector<sim::Disturbance> disturbances;
};

/// The scenarios of one speed: the nominal model, or the ensemble members
/// drawn from `ensemble` (deterministic in its seed; member k's draw does not
/// depend on the number of members after it).
/// Then, with appendDisturbedScenarios, one scenario per study disturbance.
std::vector<Scenario> makeScenarios(const sim::ModelParams& nominal, const Study& study,
                                    double speed, const EnsembleSpec& ensemble);

/// Appends to `out` one scenario per entry of study.disturbances, at
/// `speed`, on the nominal model from the study's initial condition, its
/// label the speed and the disturbance's text (sim/disturbance.h). They
/// are scored like ensemble members and reduced with them (mean or worst);
/// the stability term and radius constraint, computed on member 0, skip them.
void appendDisturbedScenarios(const sim::ModelParams& nominal, const Study& study, double speed,
                              std::vector<Scenario>& out);

/// The objective terms of one scenario, in their units (study.h).
struct Terms {
  double speed_rms = 0;     ///< [m/s]
  double period = 0;        ///< |T − T*| [s]
  double apex = 0;          ///< |z − z*| [m]
  double pitch = 0;         ///< max − min [rad]
  double hop_variation = 0; ///< RMS Δ speed [m/s] + RMS Δ pitch peak [rad]
  double cost_of_transport = 0;
  double energy_per_hop = 0;    ///< [kJ]
  double spectral_radius = 0;   ///< 0 if the stability term is off.
};

struct ScenarioScore {
  std::string label;
  bool failed = false;
  std::string reason;          ///< Why it failed; empty otherwise.
  double cost = 0;
  std::vector<double> constraints;  ///< g ≤ 0 feasible, in normalized units.
  Terms terms;
  sim::GaitMetrics metrics;
  double leg_angle_max = 0;    ///< Largest |θ_f| commanded [rad].
};

struct CandidateScore {
  double cost = 0;                  ///< Reduced over the scenarios.
  std::vector<double> constraints;  ///< Worst over the scenarios.
  bool failed = false;              ///< Any scenario failed.
  std::string reason;               ///< The first failure, with its scenario.
  std::vector<ScenarioScore> scenarios;
};

class CandidateEvaluator {
 public:
  /// `scenarios` must not be empty; `base` gives the untuned keys.
  CandidateEvaluator(const Study& study, controller::FsmParams base,
                     std::vector<Scenario> scenarios);

  /// Scores each parameter set (xdot_d is set per scenario). Parallel;
  /// results in input order; never throws for a bad candidate.
  /// `on_candidate(i, score)`, if given, is called once per candidate as
  /// soon as all its scenarios are done (from the worker thread, one call at
  /// a time), e.g. to checkpoint it.
  std::vector<CandidateScore> evaluate(
      const std::vector<controller::FsmParams>& candidates,
      const std::function<void(int, const CandidateScore&)>& on_candidate = {}) const;

  /// One scenario of one candidate, serial (the building block of evaluate).
  ScenarioScore scoreScenario(const controller::FsmParams& params, const Scenario& sc) const;

  const std::vector<Scenario>& scenarios() const { return scenarios_; }
  int numConstraints() const { return study_.constraints.count(); }
  /// Names of the constraints, in order.
  std::vector<std::string> constraintNames() const;

 private:
  const Study& study_;
  controller::FsmParams base_;
  std::vector<Scenario> scenarios_;
};

/// RMS over the last `window` hops of (hop speed − desired) [m/s]; NaN if
/// the run has no hop.
double speedRms(const sim::RunSummary& run, double desired, int window);

/// Largest pitch minus smallest pitch over the last `window` hops [rad];
/// NaN if the run has no hop.
double pitchExcursion(const sim::RunSummary& run, int window);

/// Mean of the last `window` hop speeds [m/s]; NaN if the run has no hop.
double meanHopSpeed(const sim::RunSummary& run, int window);

/// Over the last `window` hops: RMS of the hop-to-hop change of the speed
/// [m/s] plus RMS of the change of the pitch peak [rad]; NaN with < 2 hops.
double hopVariation(const sim::RunSummary& run, int window);

}  // namespace hoptune::optimize
