#include "optimize/study_acceptance.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include "common/progress.h"
#include "common/text.h"
#include "optimize/candidate_evaluator.h"
#include "optimize/study_runner.h"
#include "sim/fsm_source.h"
#include "sim/kenken_model.h"
#include "sim/simulation.h"

namespace hoptune::optimize {
namespace {

/// The radius `g` allows a report to claim: one only at a period-one cycle
/// (a spectral radius means something only at a fixed point), with the
/// regression's interval when `interval`.
ClaimedRadius claimedRadius(const GaitStability& g, double residual_max, bool interval) {
  ClaimedRadius c;
  const bool cycle = g.hasCycle(residual_max);
  c.radius = cycle ? g.spectral_radius() : NAN;
  c.note = g.noCycleReason(residual_max);
  if (interval && cycle && g.method == StabilityMethod::kRegression) {
    c.lower = g.regression.radius_lower;
    c.upper = g.regression.radius_upper;
  }
  return c;
}

/// The first cloud of `g`'s regression at a cycle, when a second one
/// replaced it; pairs 0 otherwise.
FirstCloud firstCloud(const GaitStability& g, double residual_max) {
  if (!g.hasCycle(residual_max) || g.method != StabilityMethod::kRegression || g.first_pairs <= 0)
    return {};
  return {g.first_pairs, g.first_radius, g.first_lower, g.first_upper};
}

}  // namespace

AcceptanceResult runAcceptance(const Study& study, const sim::ModelParams& model,
                               const controller::FsmParams& start,
                               const controller::FsmParams& best, double speed, bool stability,
                               bool progress) {
  const std::string label = speedLabel(study, speed);
  controller::FsmParams start_at = start;
  start_at.xdot_d = speed;
  std::fprintf(stderr, "study %s: %.0f s runs of the start and best sets\n", label.c_str(),
               study.acceptance.duration);
  AcceptanceResult r;
  sim::SpeedRun* const runs[2] = {&r.start_run, &r.best_run};
  const controller::FsmParams* const sets[2] = {&start_at, &best};
#pragma omp parallel for schedule(static, 1)
  for (int k = 0; k < 2; ++k)
    *runs[k] = sim::runAtSpeed(model, *sets[k], speed, study.acceptance.duration, study.initial,
                               false);
  if (!stability) return r;
  r.stability = true;
  const double residual_max = study.stability.residual_max;
  // Each analysis reports its phases with an ETA, and ends early (partial)
  // on a stop request.
  auto analyze = [&](const controller::FsmParams& params, bool report, const std::string& what) {
    common::ProgressLine line(label + " " + what, progress);
    GaitStabilityOptions o = gaitStabilityOptions(study, report);
    o.monitor = progressMonitor(line);
    return analyzeGait(model, params, speed, o);
  };
  std::fprintf(stderr, "study %s: stability of the best set\n", label.c_str());
  r.best_gait = analyze(best, true, "best set");
  r.best = claimedRadius(r.best_gait, residual_max, true);
  r.first_cloud = firstCloud(r.best_gait, residual_max);
  // In a library only the best set is analysed: the start set (the study's
  // start file, not the speed's warm start) was tuned for another speed, so
  // its radius here tells little, and each radius costs tens of strides per
  // speed.
  if (study.speeds.size() > 1) {
    r.start.note = "not analysed in a library";
    return r;
  }
  if (r.best_gait.stopped) return r;  // the caller writes what there is, and stops
  std::fprintf(stderr, "study %s: stability of the start set\n", label.c_str());
  const GaitStability start_gait = analyze(start_at, false, "start set");
  r.start = claimedRadius(start_gait, residual_max, false);
  r.stopped = start_gait.stopped;
  return r;
}

double worstSpeedError(const sim::RunSummary& run, double speed, int from) {
  const int n = static_cast<int>(run.hops.size());
  if (from < 0 || from >= n) return NAN;
  double worst = 0;
  for (int k = from; k < n; ++k) {
    const double e = std::abs(run.hops[k].forward_speed - speed);
    worst = std::isfinite(e) ? std::max(worst, e) : INFINITY;
  }
  return worst;
}

PushRecovery judgePushRecovery(const sim::RunSummary& run, double speed,
                               const PushRecoverySpec& spec) {
  PushRecovery r;
  r.speed = speed;
  r.spec = spec;
  sim::Disturbance d;
  d.push = spec.push;
  r.push = sim::disturbanceText(d);
  r.fell = run.fell();
  r.fall_detail = run.detail;
  const auto rec = std::find_if(run.disturbances.begin(), run.disturbances.end(),
                                [](const sim::AppliedDisturbance& a) {
                                  return a.disturbance.kind == sim::Disturbance::Kind::kPush;
                                });
  if (rec != run.disturbances.end() && rec->applied) {
    r.applied = true;
    r.push_start = rec->start;
    r.push_end = rec->end;
  }
  if (r.fell) {
    r.reason = std::string("fell: ") + run.detail;
    return r;
  }
  if (!r.applied) {
    r.reason = "the push never started (its trigger did not occur in the run)";
    return r;
  }
  const int n = static_cast<int>(run.hops.size());
  for (int k = 0; k < n && r.first_hop < 0; ++k)
    if (run.hops[k].touchdown >= r.push_end) r.first_hop = k;
  const int from = r.first_hop < 0 ? n : r.first_hop + spec.recovery_hops;
  r.judged = std::max(0, n - from);
  r.first_judged = from < n ? from : -1;
  if (r.judged < spec.judged_hops) {
    r.reason = "only " + std::to_string(r.judged) + " complete hops after the " +
               std::to_string(spec.recovery_hops) + " recovery hops, fewer than " +
               std::to_string(spec.judged_hops) + " (push earlier or run longer)";
    return r;
  }
  const double worst = worstSpeedError(run, speed, from);
  r.worst_error = worst;
  r.pass = worst <= spec.speed_tolerance;
  if (!r.pass) {
    char b[160];
    std::snprintf(b, sizeof b, "a hop %.3f m/s from the desired speed, beyond ±%g m/s",
                  worst, spec.speed_tolerance);
    r.reason = b;
  }
  return r;
}

PushRecovery runPushRecovery(const sim::ModelParams& model_params, controller::FsmParams params,
                             double speed, double duration, const sim::InitialCondition& initial,
                             const PushRecoverySpec& spec) {
  params.xdot_d = speed;
  try {
    sim::KenkenModel model(model_params);
    sim::FsmSource source(params);
    sim::RunOptions opt;
    opt.duration = duration;
    opt.initial = initial;
    opt.record = false;
    sim::Disturbance d;
    d.push = spec.push;
    opt.disturbances = {d};
    return judgePushRecovery(sim::runSimulation(model, &source, opt).summary, speed, spec);
  } catch (const std::exception& e) {
    PushRecovery r;
    r.speed = speed;
    r.spec = spec;
    r.reason = std::string("the run could not be made: ") + e.what();
    return r;
  }
}

std::vector<BeatStartRow> beatStartRows(const Study& study, const sim::SpeedRun& start,
                                        const sim::SpeedRun& best) {
  auto value = [&](const std::string& measure, const sim::SpeedRun& r) {
    if (r.metrics.fell) return double(NAN);
    if (measure == "speed_rms") return speedRms(r.result.summary, r.desired_speed, study.window);
    if (measure == "hop_variation") return hopVariation(r.result.summary, study.window);
    return pitchExcursion(r.result.summary, study.window);  // "pitch"
  };
  std::vector<BeatStartRow> rows;
  for (const std::string& m : study.acceptance.beat_start) {
    BeatStartRow row;
    row.measure = m;
    row.name = m == "speed_rms"       ? "speed RMS error [m/s]"
               : m == "hop_variation" ? "hop-to-hop variation [m/s + rad]"
                                      : "pitch excursion [rad]";
    row.start = value(m, start);
    row.best = value(m, best);
    row.beaten = std::isfinite(row.best) && (!std::isfinite(row.start) || row.best < row.start);
    rows.push_back(row);
  }
  return rows;
}

std::string beatStartSentence(const Study& study, const std::vector<BeatStartRow>& rows) {
  if (rows.empty()) return "";
  std::string won, lost;
  for (const BeatStartRow& r : rows) {
    const std::string item = r.name + " " + common::tableNumber(r.best, "%.3f") + " against " +
                             (std::isfinite(r.start) ? common::tableNumber(r.start, "%.3f")
                                                     : std::string("a fall"));
    (r.beaten ? won : lost) += (((r.beaten ? won : lost).empty()) ? "" : ", ") + item;
  }
  const std::string over = "over the " + common::tableNumber(study.acceptance.duration, "%.0f") +
                           " s runs (last " + std::to_string(study.window) + " hops)";
  if (lost.empty()) return "The tuned set beats its start " + over + ": " + won + ".";
  return "The tuned set does NOT beat its start " + over + " on " + lost +
         (won.empty() ? "" : " (it does on " + won + ")") + ".";
}

}  // namespace hoptune::optimize
