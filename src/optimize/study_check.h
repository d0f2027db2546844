#pragma once
/// @file
/// `hoptune check`: keeps committed study results honest. For every results
/// folder (one written by runStudy) it
/// - reads the resolved study (study.yaml) and its acceptance criteria;
/// - checks that the model file still hashes to what the study used, and
///   that best_params.yaml holds the recorded best values;
/// - re-simulates every best set for the acceptance duration, recomputes
///   its metrics and, where the study records one, its spectral radius;
/// - runs it again with each acceptance.push_recovery push, one row per
///   speed and push (study_acceptance.h, runPushRecovery);
/// - fails a row if a criterion is not met or a recorded number no longer
///   reproduces within the study's tolerance (|now − recorded| ≤ abs +
///   rel·|recorded|).
/// Recorded runs (simulate, actuator, sweep, poincare outputs) are checked
/// by run_check.h, with the same rows and report.

#include <functional>
#include <string>
#include <vector>

namespace hoptune::optimize {

struct CheckRow {
  std::string study;      ///< The study's name, or a recorded run's folder (e.g. "characteristic/passive_drop").
  std::string speed;      ///< "1.00", or "-" for study-wide rows.
  std::string criterion;  ///< e.g. "speed_error <= 0.05", "reproduces: mean_speed".
  std::string recorded;   ///< Recorded value, or "-".
  std::string now;        ///< Recomputed value.
  bool pass = false;
  /// A passing row that flags something a reader must know (an infeasible
  /// best set): shown as "warn", not counted as a failure.
  bool warning = false;
};

struct CheckReport {
  std::vector<CheckRow> rows;
  bool pass() const;
  int failures() const;
  int warnings() const;
  /// Markdown table of every row: failures first (FAIL), then warnings
  /// (warn), then the rows that pass (ok).
  std::string table() const;
};

struct CheckOptions {
  bool stability = true;  ///< Recompute spectral radii (the expensive part).
  /// Check only these desired speeds of the study (empty: all of them). A
  /// speed the study does not have gives a failing row that lists the ones
  /// it has, so a typo cannot pass as "nothing to check".
  std::vector<double> speeds;
  std::function<std::string(const std::string&)> resolve;
  bool progress = true;
  /// Recorded runs (run_check.h): the hoptune binary that re-runs their
  /// command (`hoptune check` passes itself), the relative tolerance of
  /// their numbers, and the model file of a record that names none (the
  /// commands' default).
  std::string hoptune_binary;
  double run_rel_tol = 1e-9;
  std::string default_model = "studies/models/kenken.yaml";
};

/// Checks one results folder. Never throws for a failed criterion; a folder
/// that cannot be read gives a failing row that says why.
CheckReport checkStudyResults(const std::string& results_dir, const CheckOptions& options);

/// The desired speeds a results folder's study.yaml lists (empty if it
/// cannot be read; checkStudyResults then reports why).
std::vector<double> studyResultSpeeds(const std::string& results_dir,
                                      const std::function<std::string(const std::string&)>& resolve);

/// One unit of `hoptune check` work: a results folder and one of its speeds
/// (NaN: the whole folder: a recorded run (run_check.h), or a study folder
/// whose study.yaml could not be read).
struct CheckItem {
  std::string dir;
  double speed;
};

/// Every (folder, speed) item of `dirs`, and the share of them that shard
/// `index` of `count` checks: item i goes to shard i mod count, in the order
/// of `dirs` and of each study's speeds. The shards are disjoint and their
/// union is every item, so `count` CI jobs check everything exactly once.
std::vector<CheckItem> checkShard(const std::vector<std::string>& dirs, int index, int count,
                                  const std::function<std::string(const std::string&)>& resolve);

/// The results folders under `root` (every directory holding a study.yaml,
/// not descending into it), sorted.
std::vector<std::string> findStudyResults(const std::string& root);

}  // namespace hoptune::optimize
