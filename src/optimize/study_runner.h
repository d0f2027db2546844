#pragma once
/// @file
/// Runs a study end to end: for each desired speed of the study (one speed,
/// or a gait library), map the tuned parameters to the unit box, run the
/// chosen search through the candidate evaluator (study_search.h), run the
/// start and best sets for the acceptance duration (study_acceptance.h),
/// and write the results folder (its texts from study_reports.h).
///
/// Determinism: the search and the evaluator are deterministic, and a
/// candidate's score depends only on its parameters, so the results depend
/// only on the study file (and its seed), never on the number of threads.
///
/// Checkpoint and resume: after every evaluated candidate the runner
/// rewrites `checkpoint.json` (study_checkpoint.h) with every evaluation so
/// far, keyed by the exact bits of the candidate. A resumed run
/// replays the search from the start; every candidate already in the
/// checkpoint is answered from it instead of being simulated again, so a run
/// killed at any moment (even with kill -9) and resumed loses no evaluation
/// that had been checkpointed and ends with the same result as an
/// uninterrupted run.
///
/// Results folder (`out`):
/// - study.yaml: the resolved study; study_info.json: study name, seed, git
///   revision, model file and hash (what `hoptune export` reads);
/// - per speed (the folder itself for one speed, v_<speed>/ for a library):
///   history.csv, best_params.yaml, convergence.png, comparison.md (against
///   the start set), stability/ (the Poincaré report of the best set) and
///   summary.json (what `hoptune check` verifies);
/// - library.md and library.png for a gait library;
/// - run_info.json: threads and wall times, and under mpirun the number of
///   ranks and how many shared tasks each ran (the only file that differs
///   between runs on different machines, thread or rank counts).

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimize/candidate_evaluator.h"
#include "optimize/study.h"

namespace hoptune::optimize {

struct StudyRunOptions {
  std::string out;              ///< Results folder.
  bool resume = false;          ///< Continue from out/checkpoint.json.
  bool fresh = false;           ///< Discard an existing checkpoint.
  /// Redo the reports (acceptance runs, comparison.md, stability/,
  /// summary.json, library.md) of the search already in `out`, without
  /// searching: for report settings changed since (e.g. the regression's
  /// pairs_undecided). Refused unless the study searches exactly as the one
  /// in out/study.yaml (same checkpoint hash) on the same model, and each
  /// best_params.yaml is the recorded best. checkpoint.json, history.csv,
  /// convergence.png and run_info.json are left as they are.
  bool report_only = false;
  /// With report_only: only these speeds (empty: all); the others keep
  /// their reports and only enter library.md.
  std::vector<double> report_speeds;
  bool report_stability = true; ///< Poincaré report of each best set.
  bool compare = true;          ///< Re-simulate start and best for comparison.md.
  bool progress = true;         ///< Live progress line on stderr.
  std::string git_revision;     ///< Recorded in study_info.json.
  /// Resolves a data path of the study (model, start set).
  std::function<std::string(const std::string&)> resolve;
  /// Test hook: called after every checkpoint with the number of evaluations.
  std::function<void(int)> after_checkpoint;
};

/// Physical value of each tuned parameter at u ∈ [0, 1]^n, and back.
std::vector<double> toPhysical(const Study& study, const std::vector<double>& u);
std::vector<double> toUnit(const Study& study, const std::vector<double>& values);
/// The start set with the tuned keys set to `values`.
controller::FsmParams applyValues(const Study& study, controller::FsmParams base,
                                  const std::vector<double>& values);
/// The values of the tuned keys in `params`, in the study's order (the
/// inverse of applyValues).
std::vector<double> tunedValues(const Study& study, const controller::FsmParams& params);

/// How progress lines and plot titles name one speed of a study:
/// "<name> v=<speed, 2 decimals>".
std::string speedLabel(const Study& study, double speed);
/// The folder of one speed of a gait library, inside its results folder:
/// "v_<speed, 2 decimals>".
std::string speedDirName(double speed);

/// How one speed of a study ended.
struct SpeedOutcome {
  double speed = 0;                 ///< Desired speed [m/s].
  std::vector<double> best_values;  ///< The tuned keys of the best set, in the study's order.
  CandidateScore best;              ///< Its cost, constraints and failure (no scenarios).
  int evaluations = 0;              ///< Candidates evaluated.
  int failed = 0;                   ///< Of which failed.
  std::string stop_reason;          ///< Why the search stopped.
  nlohmann::json summary;           ///< What summary.json holds.
};

struct StudyOutcome {
  std::vector<SpeedOutcome> speeds;
};

/// Throws StudyError for a study that cannot run (bad checkpoint, unwritable
/// folder); never for a bad candidate.
StudyOutcome runStudy(const Study& study, const StudyRunOptions& options);

/// The keys in which `params` differs from the best set a speed's
/// summary.json records (every field of its best_params, and best.values of
/// the tuned keys as "best.values.<key>" where best_params agrees),
/// comma-separated; empty when identical. A missing or non-numeric recorded
/// value counts as a difference. `hoptune check` reports it, and
/// `study --report-only` refuses a set that differs.
std::string recordedBestDifference(const Study& study, const nlohmann::json& summary,
                                   const controller::FsmParams& params);

/// The git revision of the source tree `dir` ("<sha>" or "<sha>-dirty"),
/// or "unknown".
std::string gitRevision(const std::string& dir);

/// The analysis options of a study's stability section for its best sets'
/// reports (`report`: with the step-size study and decay check) and for
/// `hoptune check` (without).
GaitStabilityOptions gaitStabilityOptions(const Study& study, bool report);

}  // namespace hoptune::optimize
