#include "optimize/candidate_evaluator.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <random>
#include <utility>

#include "optimize/gait_stability.h"
#include "optimize/scenario_score_codec.h"
#include "parallel/byte_codec.h"
#include "parallel/cluster.h"
#include "sim/fsm_source.h"
#include "sim/kenken_model.h"
#include "sim/simulation.h"

namespace hoptune::optimize {
namespace {

// Constraint units: pitch in 0.1 rad (about 6°), leg angle in 0.1 rad,
// currents in mA, speeds in 0.1 m/s and the radius in 0.1, so that a unit
// violation means about the same to every algorithm and to the penalty of
// the unconstrained ones.
constexpr double kAngleUnit = 0.1;
constexpr double kCurrentUnit = 1e-3;
constexpr double kSpeedUnit = 0.1;
constexpr double kRadiusUnit = 0.1;
constexpr double kInf = 1e300;
// Constraint value of a fallen candidate: larger than any violation a gait
// that did not fall can reach (the controller declares a fall beyond
// fall_phi_max, so pitch violations stay below about 8 units), so that with
// any penalty weight a fall ranks behind every gait that kept hopping.
constexpr double kFallViolation = 10.0;

/// Uniform in [−1, 1] from a 64-bit draw, portable (no std distribution).
double symmetric(std::uint64_t bits) {
  return 2.0 * static_cast<double>(bits >> 11) * 0x1.0p-53 - 1.0;
}

/// SplitMix64: independent streams from (seed, member).
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Wraps the FSM adapter to record the largest commanded touchdown angle.
class MonitoredFsm : public sim::InputSource {
 public:
  explicit MonitoredFsm(const controller::FsmParams& p) : fsm_(p) {}
  controller::CurrentCommand update(const controller::SensorReading& r) override {
    const controller::CurrentCommand c = fsm_.update(r);
    if (fsm_.state().phase == controller::Phase::kSwing)
      leg_angle_max_ = std::max(leg_angle_max_, std::abs(fsm_.state().theta_touchdown));
    return c;
  }
  int phase() const override { return fsm_.phase(); }
  double legAngleMax() const { return leg_angle_max_; }

 private:
  sim::FsmSource fsm_;
  double leg_angle_max_ = 0;
};

/// Scores `out` as failed for `why` at time `t` [s]: the fall penalty
/// fall_penalty·(2 − t/duration), so that surviving longer is better, and
/// every constraint violated.
void failScenario(const Study& study, const std::string& why, double t, ScenarioScore& out) {
  out.failed = true;
  out.reason = why;
  const double frac = std::clamp(t / study.duration, 0.0, 1.0);
  out.cost = study.objective.fall_penalty * (2.0 - frac);
  out.constraints.assign(study.constraints.count(), kFallViolation);
}

/// Runs `params` in scenario `sc` for the study's duration (stopping at a
/// fall) and puts the gait's metrics and largest commanded touchdown angle
/// into `out`. Returns the run.
sim::RunSummary simulateScenario(const Study& study, const controller::FsmParams& params,
                                 const Scenario& sc, ScenarioScore& out) {
  sim::KenkenModel model(sc.model);
  MonitoredFsm source(params);
  sim::RunOptions opt;
  opt.duration = study.duration;
  opt.initial = sc.initial;
  opt.record = false;
  opt.stop_on_fall = true;
  opt.stop_on_controller_fall = true;
  opt.disturbances = sc.disturbances;
  sim::RunResult run = sim::runSimulation(model, &source, opt);
  sim::MetricOptions mo;
  mo.desired_speed = sc.speed;
  mo.window = study.window;
  out.metrics =
      sim::computeGaitMetrics(run.summary, model.totalMass(), sc.model.simulation.gravity, mo);
  out.leg_angle_max = source.legAngleMax();
  return std::move(run.summary);
}

/// The spectral radius the stability term and constraint charge: of the
/// apex map at the settled gait, without Newton iterations, or
/// no_cycle_radius for a gait without a period-one cycle.
double chargedRadius(const Study& study, const controller::FsmParams& params, const Scenario& sc) {
  GaitStabilityOptions so;
  so.accuracy = study.stability.accuracy;
  so.settle = study.stability.settle;
  so.epsilon = study.stability.epsilon;
  so.newton = 0;
  so.step_study = false;
  so.check_decay = false;
  so.initial = sc.initial;
  const GaitStability g = analyzeGait(sc.model, params, sc.speed, so);
  return !g.ok || !(g.residual() <= study.stability.residual_max)
             ? study.stability.no_cycle_radius
             : g.spectral_radius();
}

/// The objective terms of a gait that kept hopping for the scored window;
/// the radius only for the first scenario of a study that uses it.
Terms objectiveTerms(const Study& study, const controller::FsmParams& params, const Scenario& sc,
                     const sim::RunSummary& run, const sim::GaitMetrics& m) {
  const ObjectiveSpec& o = study.objective;
  Terms t;
  t.speed_rms = speedRms(run, sc.speed, study.window);
  t.period = std::abs(m.mean_period - o.period_target);
  t.apex = std::abs(m.mean_apex_height - o.apex_target);
  t.pitch = m.pitch_max - m.pitch_min;
  t.hop_variation = hopVariation(run, study.window);
  t.cost_of_transport = std::isfinite(m.cost_of_transport) ? m.cost_of_transport : 1e3;
  t.energy_per_hop = m.supply_energy_per_hop / 1000.0;
  if (study.evaluatorUsesStability() && sc.member == 0)
    t.spectral_radius = chargedRadius(study, params, sc);
  return t;
}

/// The weighted sum of the terms.
double weightedCost(const ObjectiveSpec& o, const Terms& t) {
  return o.speed_error * t.speed_rms + o.period * t.period + o.apex_height * t.apex +
         o.pitch * t.pitch + o.hop_variation * t.hop_variation +
         o.cost_of_transport * t.cost_of_transport + o.energy_per_hop * t.energy_per_hop +
         o.stability * t.spectral_radius;
}

/// The active constraints' values g (≤ 0: met) of a scored scenario, in
/// their units; the radius constraint is met by every member but the first.
std::vector<double> constraintValues(const ConstraintSpec& c, const controller::FsmParams& params,
                                     const Scenario& sc, const ScenarioScore& s) {
  std::vector<double> g;
  if (c.pitch_max < kInf) g.push_back((s.metrics.pitch_max - c.pitch_max) / kAngleUnit);
  if (c.pitch_min > -kInf) g.push_back((c.pitch_min - s.metrics.pitch_min) / kAngleUnit);
  if (c.leg_angle_max < kInf) g.push_back((s.leg_angle_max - c.leg_angle_max) / kAngleUnit);
  if (c.current_max < kInf)
    g.push_back((std::max({params.i_c, params.i1_max, params.i2_max}) - c.current_max) /
                kCurrentUnit);
  if (c.speed_rms_max < kInf) g.push_back((s.terms.speed_rms - c.speed_rms_max) / kSpeedUnit);
  if (c.spectral_radius_max < kInf)
    g.push_back(sc.member == 0 ? (s.terms.spectral_radius - c.spectral_radius_max) / kRadiusUnit
                               : -1.0);
  return g;
}

}  // namespace

std::vector<Scenario> makeScenarios(const sim::ModelParams& nominal, const Study& study,
                                    double speed, const EnsembleSpec& e) {
  std::vector<Scenario> out;
  char label[64];
  if (e.members == 0) {
    Scenario s;
    s.speed = speed;
    s.model = nominal;
    s.initial = study.initial;
    std::snprintf(label, sizeof label, "v=%.2f", speed);
    s.label = label;
    out.push_back(s);
  }
  for (int m = 0; m < e.members; ++m) {
    Scenario s;
    s.speed = speed;
    s.member = m;
    s.model = nominal;
    s.initial = study.initial;
    if (!(m == 0 && e.include_nominal)) {
      std::mt19937_64 rng(mix(e.seed * 1000003ULL + static_cast<std::uint64_t>(m)));
      for (const auto& [field, half_width] : e.relative) {
        double* v = sim::findModelField(s.model, field);
        if (!v) throw StudyError(study.file + ": ensemble field '" + field + "' is unknown");
        *v *= 1.0 + half_width * symmetric(rng());
      }
      s.initial.drop_height = std::max(0.0, s.initial.drop_height + e.drop_height * symmetric(rng()));
      s.initial.forward_speed += e.forward_speed * symmetric(rng());
      try {
        sim::validate(s.model, study.file + " ensemble member " + std::to_string(m));
      } catch (const std::exception& ex) {
        throw StudyError(std::string(ex.what()) +
                         " (reduce the ensemble's relative half-widths)");
      }
    }
    std::snprintf(label, sizeof label, "v=%.2f m%d", speed, m);
    s.label = label;
    out.push_back(s);
  }
  appendDisturbedScenarios(nominal, study, speed, out);
  return out;
}

void appendDisturbedScenarios(const sim::ModelParams& nominal, const Study& study, double speed,
                              std::vector<Scenario>& out) {
  char label[32];
  std::snprintf(label, sizeof label, "v=%.2f ", speed);
  for (std::size_t k = 0; k < study.disturbances.size(); ++k) {
    Scenario s;
    s.speed = speed;
    s.member = -1 - static_cast<int>(k);
    s.model = nominal;
    s.initial = study.initial;
    s.disturbances = {study.disturbances[k]};
    s.label = label + sim::disturbanceText(study.disturbances[k]);
    out.push_back(s);
  }
}

double speedRms(const sim::RunSummary& run, double desired, int window) {
  const int n = std::min<int>(window, static_cast<int>(run.hops.size()));
  if (n == 0) return std::nan("");
  double sum = 0;
  for (int k = static_cast<int>(run.hops.size()) - n; k < static_cast<int>(run.hops.size()); ++k) {
    const double d = run.hops[k].forward_speed - desired;
    sum += d * d;
  }
  return std::sqrt(sum / n);
}

double pitchExcursion(const sim::RunSummary& run, int window) {
  const int n = std::min<int>(window, static_cast<int>(run.hops.size()));
  if (n == 0) return std::nan("");
  double top = -INFINITY, bottom = INFINITY;
  for (int k = static_cast<int>(run.hops.size()) - n; k < static_cast<int>(run.hops.size()); ++k) {
    top = std::max(top, run.hops[k].pitch_max);
    bottom = std::min(bottom, run.hops[k].pitch_min);
  }
  return top - bottom;
}

double meanHopSpeed(const sim::RunSummary& run, int window) {
  const int n = std::min<int>(window, static_cast<int>(run.hops.size()));
  if (n == 0) return std::nan("");
  double sum = 0;
  for (int k = static_cast<int>(run.hops.size()) - n; k < static_cast<int>(run.hops.size()); ++k)
    sum += run.hops[k].forward_speed;
  return sum / n;
}

double hopVariation(const sim::RunSummary& run, int window) {
  const int n = std::min<int>(window, static_cast<int>(run.hops.size()));
  if (n < 2) return std::nan("");
  double dv = 0, dp = 0;
  const int first = static_cast<int>(run.hops.size()) - n;
  for (int k = first + 1; k < first + n; ++k) {
    const double a = run.hops[k].forward_speed - run.hops[k - 1].forward_speed;
    const double b = run.hops[k].pitch_max - run.hops[k - 1].pitch_max;
    dv += a * a;
    dp += b * b;
  }
  return std::sqrt(dv / (n - 1)) + std::sqrt(dp / (n - 1));
}

CandidateEvaluator::CandidateEvaluator(const Study& study, controller::FsmParams base,
                                       std::vector<Scenario> scenarios)
    : study_(study), base_(base), scenarios_(std::move(scenarios)) {
  if (scenarios_.empty()) throw StudyError(study.file + ": a study needs at least one scenario");
}

std::vector<std::string> CandidateEvaluator::constraintNames() const {
  std::vector<std::string> n;
  const auto& c = study_.constraints;
  if (c.pitch_max < kInf) n.push_back("pitch_max");
  if (c.pitch_min > -kInf) n.push_back("pitch_min");
  if (c.leg_angle_max < kInf) n.push_back("leg_angle_max");
  if (c.current_max < kInf) n.push_back("current_max");
  if (c.speed_rms_max < kInf) n.push_back("speed_rms_max");
  if (c.spectral_radius_max < kInf) n.push_back("spectral_radius_max");
  return n;
}

ScenarioScore CandidateEvaluator::scoreScenario(const controller::FsmParams& params_in,
                                                const Scenario& sc) const {
  ScenarioScore out;
  out.label = sc.label;
  controller::FsmParams params = params_in;
  params.xdot_d = sc.speed;
  try {
    controller::validate(params, "candidate");
  } catch (const std::exception& e) {
    failScenario(study_, std::string("invalid parameters: ") + e.what(), 0, out);
    return out;
  }
  try {
    const sim::RunSummary run = simulateScenario(study_, params, sc, out);
    if (run.fell()) {
      failScenario(study_, std::string(sim::toString(run.end)) + ": " + run.detail,
                   run.duration_simulated, out);
      return out;
    }
    if (out.metrics.hops < study_.window) {
      failScenario(study_,
                   "only " + std::to_string(out.metrics.hops) +
                       " hops, fewer than the scored window of " + std::to_string(study_.window),
                   run.duration_simulated * 0.5, out);
      return out;
    }
    out.terms = objectiveTerms(study_, params, sc, run, out.metrics);
    out.cost = weightedCost(study_.objective, out.terms);
    if (!std::isfinite(out.cost)) {
      failScenario(study_,
                   "non-finite cost (metrics: period " + std::to_string(out.metrics.mean_period) +
                       ")",
                   run.duration_simulated, out);
      return out;
    }
    out.constraints = constraintValues(study_.constraints, params, sc, out);
  } catch (const std::exception& e) {
    failScenario(study_, std::string("exception: ") + e.what(), 0, out);
  }
  return out;
}

namespace {
CandidateScore reduce(std::vector<ScenarioScore>::iterator first, int ns, int num_constraints,
                      EnsembleSpec::Reduce how) {
  CandidateScore c;
  c.constraints.assign(num_constraints, -kInf);
  double sum = 0, worst = -kInf;
  for (int j = 0; j < ns; ++j) {
    ScenarioScore& s = *(first + j);
    sum += s.cost;
    worst = std::max(worst, s.cost);
    for (int q = 0; q < num_constraints; ++q)
      c.constraints[q] = std::max(c.constraints[q], s.constraints[q]);
    if (s.failed && !c.failed) {
      c.failed = true;
      c.reason = s.label + ": " + s.reason;
    }
    c.scenarios.push_back(s);
  }
  c.cost = how == EnsembleSpec::Reduce::kWorst ? worst : sum / ns;
  return c;
}

/// A pair failed for a reason outside its simulation (an exception that is
/// not a std::exception, a malformed result from another rank): twice the
/// fall penalty and every constraint violated.
ScenarioScore failedPair(const Study& study, const std::string& label, std::string reason,
                         int num_constraints) {
  ScenarioScore s;
  s.label = label;
  s.failed = true;
  s.reason = std::move(reason);
  s.cost = study.objective.fall_penalty * 2;
  s.constraints.assign(num_constraints, kFallViolation);
  return s;
}

/// Scores pair k of the batch (candidate k / ns, scenario k % ns); never throws.
ScenarioScore scorePair(const CandidateEvaluator& ev, const Study& study,
                        const std::vector<controller::FsmParams>& candidates, int k) {
  const int ns = static_cast<int>(ev.scenarios().size());
  try {
    return ev.scoreScenario(candidates[k / ns], ev.scenarios()[k % ns]);
  } catch (...) {
    return failedPair(study, ev.scenarios()[k % ns].label, "unknown exception",
                      ev.numConstraints());
  }
}

/// Pair k as rank `from` returned it: a result that does not decode, is of
/// another scenario, has the wrong number of constraints or a non-finite
/// cost is scored failed with the reason, as the in-process evaluator
/// scores a non-finite cost.
ScenarioScore receivedPair(const CandidateEvaluator& ev, const Study& study, int k,
                           const std::string& bytes, int from) {
  const Scenario& sc = ev.scenarios()[k % ev.scenarios().size()];
  const std::string source = "the result from rank " + std::to_string(from);
  ScenarioScore s;
  try {
    s = decodeScenarioScore(bytes);
  } catch (const parallel::ByteCodecError& e) {
    return failedPair(study, sc.label, source + " is malformed (" + e.what() + ")",
                      ev.numConstraints());
  }
  if (s.label != sc.label || static_cast<int>(s.constraints.size()) != ev.numConstraints())
    return failedPair(study, sc.label, source + " is of another scenario or study (" + s.label + ")",
                      ev.numConstraints());
  if (!s.failed && !std::isfinite(s.cost))
    return failedPair(study, sc.label, source + " has a non-finite cost", ev.numConstraints());
  return s;
}

/// How a fault message names pair k: its candidate's tuned values and its scenario.
std::string describePair(const CandidateEvaluator& ev, const Study& study,
                         const std::vector<controller::FsmParams>& candidates, int k) {
  const int ns = static_cast<int>(ev.scenarios().size());
  const int nc = static_cast<int>(candidates.size());
  std::string d = "candidate " + std::to_string(k / ns + 1) + " of " + std::to_string(nc) + " (";
  char b[64];
  for (std::size_t p = 0; p < study.parameters.size(); ++p) {
    const auto* f = controller::findFsmParamField(study.parameters[p].key);
    std::snprintf(b, sizeof b, "%s%s=%.6g", p ? ", " : "", study.parameters[p].key.c_str(),
                  f ? candidates[k / ns].*(f->member) : NAN);
    d += b;
  }
  return d + ") in scenario " + ev.scenarios()[k % ns].label;
}

/// evaluate() over every MPI rank (parallel/cluster.h): the batch's pairs go
/// to the ranks as they ask; rank 0 reduces and reports each candidate as
/// its last pair arrives, and every rank then reduces all of them, in index
/// order, from the same bytes; the other ranks report each candidate then.
std::vector<CandidateScore> evaluateOnRanks(
    const CandidateEvaluator& ev, const Study& study,
    const std::vector<controller::FsmParams>& candidates,
    const std::function<void(int, const CandidateScore&)>& on_candidate) {
  const int nc = static_cast<int>(candidates.size());
  const int ns = static_cast<int>(ev.scenarios().size());
  const int ncon = ev.numConstraints();
  std::vector<ScenarioScore> flat(static_cast<size_t>(nc) * ns);
  std::vector<CandidateScore> out(nc);
  std::vector<int> remaining(nc, ns);
  std::vector<bool> reported(nc, false);
  parallel::Batch batch;
  batch.what = "evaluations";
  batch.run = [&](int k) { return encodeScenarioScore(scorePair(ev, study, candidates, k)); };
  batch.describe = [&](int k) { return describePair(ev, study, candidates, k); };
  batch.arrived = [&](int k, const std::string& bytes, int from) {
    flat[k] = receivedPair(ev, study, k, bytes, from);
    const int i = k / ns;
    if (--remaining[i] != 0) return;
    out[i] = reduce(flat.begin() + static_cast<long>(i) * ns, ns, ncon, study.ensemble.reduce);
    reported[i] = true;
    if (on_candidate) on_candidate(i, out[i]);
  };
  const parallel::BatchResult all = parallel::runBatch(nc * ns, batch);
  for (int k = 0; k < nc * ns; ++k) flat[k] = receivedPair(ev, study, k, all.results[k], all.ranks[k]);
  for (int i = 0; i < nc; ++i) {
    out[i] = reduce(flat.begin() + static_cast<long>(i) * ns, ns, ncon, study.ensemble.reduce);
    if (!reported[i] && on_candidate) on_candidate(i, out[i]);
  }
  return out;
}
}  // namespace

std::vector<CandidateScore> CandidateEvaluator::evaluate(
    const std::vector<controller::FsmParams>& candidates,
    const std::function<void(int, const CandidateScore&)>& on_candidate) const {
  if (parallel::distributed()) return evaluateOnRanks(*this, study_, candidates, on_candidate);
  const int nc = static_cast<int>(candidates.size());
  const int ns = static_cast<int>(scenarios_.size());
  const int ncon = numConstraints();
  std::vector<ScenarioScore> flat(static_cast<size_t>(nc) * ns);
  std::vector<CandidateScore> out(nc);
  std::vector<int> remaining(nc, ns);
  std::string callback_error;  // exceptions must not leave the parallel region
  // One task per (candidate, scenario); dynamic scheduling because a fall
  // ends a task early. Each task writes only its own slot; the last task of
  // a candidate reduces it, under the lock.
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < nc * ns; ++k) {
    flat[k] = scorePair(*this, study_, candidates, k);
#pragma omp critical(hoptune_candidate_reduce)
    {
      const int i = k / ns;
      if (--remaining[i] == 0) {
        out[i] = reduce(flat.begin() + static_cast<long>(i) * ns, ns, ncon,
                        study_.ensemble.reduce);
        try {
          if (on_candidate) on_candidate(i, out[i]);
        } catch (const std::exception& e) {
          if (callback_error.empty()) callback_error = e.what();
        }
      }
    }
  }
  if (!callback_error.empty()) throw StudyError(callback_error);
  return out;
}

}  // namespace hoptune::optimize
