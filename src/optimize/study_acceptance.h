#pragma once
/// @file
/// The acceptance runs of one speed of a study: its start set and its best
/// set, each run for the acceptance duration on the nominal model from the
/// study's initial condition, and (optionally) the spectral radius of each
/// gait's apex return map (gait_stability.h). Analysis only: study_reports.h
/// turns the result into comparison.md and summary.json, and the runner
/// writes the best set's stability report.

#include <cmath>
#include <string>
#include <vector>

#include "controller/fsm_params.h"
#include "optimize/gait_stability.h"
#include "optimize/study.h"
#include "sim/model_params.h"
#include "sim/speed_sweep.h"

namespace hoptune::optimize {

/// The spectral radius a report claims for one gait.
struct ClaimedRadius {
  /// Spectral radius [-]; NaN without a period-one cycle or unanalysed.
  double radius = NAN;
  /// The regression's bootstrap interval of `radius` (best set only); NaN
  /// without a cycle, with the Newton method, or for the start set.
  double lower = NAN, upper = NAN;
  /// Why there is no radius (GaitStability::noCycleReason, or "not analysed
  /// in a library"); empty when there is one, or when unanalysed.
  std::string note;
};

/// The first, undecided cloud of the best set's regression when a larger
/// second cloud replaced it (GaitStabilityOptions::pairs_undecided).
struct FirstCloud {
  int pairs = 0;  ///< 0: there was no second cloud.
  double radius = NAN, lower = NAN, upper = NAN;
};

/// What the acceptance runs of one speed found.
struct AcceptanceResult {
  sim::SpeedRun start_run;  ///< The start set, at the speed.
  sim::SpeedRun best_run;   ///< The best set.
  /// Whether the radii were sought; when not, the fields below keep their
  /// defaults.
  bool stability = false;
  ClaimedRadius start;
  ClaimedRadius best;
  FirstCloud first_cloud;   ///< Of the best set, at a cycle of the regression.
  /// The best set's analysis, with its step-size study and decay check (the
  /// input of its stability report).
  GaitStability best_gait;
  bool stopped = false;  ///< The start set's analysis was stopped on request.
};

/// Runs the start set `start` (xdot_d set to `speed`) and the best set
/// `best` of `study` at desired speed `speed` [m/s] on `model`, in parallel,
/// and with `stability` analyses their gaits: the best set's with the full
/// report's options, the start set's for its radius only, and in a gait
/// library (several speeds) not the start set's at all. Says on stderr what
/// it runs, and with `progress` each analysis's phases with an ETA. On a
/// stop request (common::stopRequested) an analysis ends early: `stopped`
/// or best_gait.stopped is then set and the result is partial.
AcceptanceResult runAcceptance(const Study& study, const sim::ModelParams& model,
                               const controller::FsmParams& start,
                               const controller::FsmParams& best, double speed, bool stability,
                               bool progress = false);

/// What a push-recovery run (acceptance.push_recovery, study.h) found.
struct PushRecovery {
  double speed = 0;           ///< ẋ_d [m/s].
  PushRecoverySpec spec;
  std::string push;           ///< The push as text (sim/disturbance.h).
  bool fell = false;
  std::string fall_detail;
  bool applied = false;       ///< The push started.
  double push_start = NAN;    ///< [s]
  double push_end = NAN;      ///< [s]
  /// Index in the run's hops of the first hop that touched down after the
  /// pulse ended (hop 1 after the push); −1 if none.
  int first_hop = -1;
  int first_judged = -1;      ///< Index of the first judged hop (first_hop + recovery_hops).
  int judged = 0;             ///< Hops judged: from first_judged to the run's end.
  double worst_error = NAN;   ///< max |hop speed − ẋ_d| over the judged hops [m/s].
  bool pass = false;
  std::string reason;         ///< Why it fails, in words; empty when it passes.
};

/// max |hop speed − `speed`| over the hops of `run` from index `from` to
/// its end [m/s]; NaN when there is none, infinite for a non-finite speed.
double worstSpeedError(const sim::RunSummary& run, double speed, int from);

/// Judges `run` (a run at ẋ_d = `speed` with spec.push as its only push):
/// no fall, the push applied, at least spec.judged_hops complete hops from
/// the recovery_hops-th hop after the push on, and each of them within
/// spec.speed_tolerance of ẋ_d. Pure.
PushRecovery judgePushRecovery(const sim::RunSummary& run, double speed,
                               const PushRecoverySpec& spec);

/// Runs `params` at `speed` for `duration` [s] from `initial` on `model`
/// with spec.push, and judges it. Never throws for a failed run.
PushRecovery runPushRecovery(const sim::ModelParams& model, controller::FsmParams params,
                             double speed, double duration, const sim::InitialCondition& initial,
                             const PushRecoverySpec& spec);
/// One measure of acceptance.beat_start on the acceptance runs of the
/// start set and the best set (lower is better).
struct BeatStartRow {
  std::string measure;   ///< "speed_rms", "hop_variation" or "pitch".
  std::string name;      ///< In words, with its unit.
  double start = NAN;    ///< NaN when the start set fell.
  double best = NAN;     ///< NaN when the best set fell.
  bool beaten = false;   ///< The best set did not fall and (the start fell or best < start).
};

/// The rows of study.acceptance.beat_start, each measure over the last
/// study.window hops of the runs.
std::vector<BeatStartRow> beatStartRows(const Study& study, const sim::SpeedRun& start,
                                        const sim::SpeedRun& best);

/// One sentence: whether the tuned set beats its start over the runs on the
/// given rows, with the numbers ("" without rows).
std::string beatStartSentence(const Study& study, const std::vector<BeatStartRow>& rows);

}  // namespace hoptune::optimize
