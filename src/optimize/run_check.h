#pragma once
/// @file
/// `hoptune check` on recorded runs: the folders that `hoptune simulate`,
/// `hoptune actuator`, `hoptune sweep` and `hoptune poincare` write (under
/// results/: characteristic/*, actuator/*, section5/*, poincare/*). Each
/// holds a record file, summary.json, sweep.json or stability.json, in which
/// the command wrote how the folder was produced: "command" (its argv,
/// exactly as given, relative paths unresolved), "model_file", "model_hash"
/// (sim::modelHash) and "git_revision". The check of such a folder
/// - compares the recorded model hash with the current model file's;
/// - re-runs the recorded command line with its --out redirected to a
///   scratch folder, by starting the hoptune binary directly
///   (common::runProgram of CheckOptions::hoptune_binary with the recorded
///   argv; no shell);
/// - compares every JSON file the re-run writes with the recorded file of
///   the same name (a sweep's speed_*/summary.json too): numbers within a
///   relative tolerance (CheckOptions::run_rel_tol, 1e-9: the runs are
///   deterministic), strings, flags and array lengths exactly. One row per
///   field (`metrics.mean_speed`, `end_reason`), or per group of them
///   (`per_hop[].apex`, `fixed_point.x`); a failing row names the first
///   element that differs and both values. Wall time, realtime factor,
///   thread counts and the git revision are not compared.
/// A record file without "command" is a failing row that says to regenerate
/// the folder with the command that wrote it.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimize/study_check.h"

namespace hoptune::optimize {

/// The record file of a recorded run in `dir`: "sweep.json",
/// "stability.json" or "summary.json", the first that exists; "" when there
/// is none or `dir` is a study's results folder (it holds study.yaml).
std::string recordFileOf(const std::string& dir);

/// The folders `hoptune check` covers under `root`, sorted: study results
/// (a study.yaml; not descended into) and recorded runs (a record file; a
/// sweep's speed_* folders belong to its sweep, and other folders below a
/// sweep are searched too, e.g. results/section5/library). `root` itself is
/// one of them when it holds a study.yaml or a record file.
std::vector<std::string> findCheckFolders(const std::string& root);

/// The argv of a re-run: `command` with argv[0] replaced by `hoptune` and
/// the value of its --out (or --out=DIR) replaced by `out`; `--out out` is
/// appended when the command has none. A --sensor-log (simulate) goes to
/// sensor_log.csv beside `out`, so a re-run writes nothing outside it.
std::vector<std::string> rerunCommand(const std::vector<std::string>& command,
                                      const std::string& hoptune, const std::string& out);

/// Appends to `report` the rows comparing `now` (a re-run's JSON) with
/// `recorded`, for the folder `name`, the file label `file` and the speed
/// label `speed`. Only the recorded fields are compared (a field the re-run
/// lacks fails); see the file comment for the groups and the tolerance.
void compareRecorded(const nlohmann::json& recorded, const nlohmann::json& now,
                     const std::string& name, const std::string& file, const std::string& speed,
                     double rel_tol, CheckReport& report);

/// Checks one recorded-run folder. Never throws; an unreadable folder, a
/// missing command or a re-run that fails to start are failing rows.
CheckReport checkRecordedRun(const std::string& dir, const CheckOptions& options);

/// checkRecordedRun for a folder with a record file (and no study.yaml),
/// checkStudyResults for any other.
CheckReport checkResultsFolder(const std::string& dir, const CheckOptions& options);

}  // namespace hoptune::optimize
