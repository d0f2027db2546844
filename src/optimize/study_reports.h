#pragma once
/// @file
/// The reports of a study run, as text: history.csv, the convergence
/// figure and its data, summary.json, comparison.md, and a gait library's
/// library.md with its figures (library, library_gains) and their data. Pure functions: each
/// takes the results and returns what the file holds; the runner
/// (study_runner.h) writes them.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/gnuplot.h"
#include "controller/fsm_params.h"
#include "optimize/study.h"
#include "optimize/study_acceptance.h"
#include "optimize/study_checkpoint.h"
#include "optimize/study_runner.h"
#include "optimize/study_search.h"

namespace hoptune::optimize {

/// history.csv: one row per evaluation (its costs, tuned values, means and
/// constraint values g_<name>, and why it failed).
std::string historyCsv(const Study& study, const std::vector<EvaluationRecord>& history,
                       const std::vector<std::string>& constraint_names);

/// convergence.dat: per evaluation its number, penalized cost, the best so
/// far and whether it failed.
std::string convergenceData(const std::vector<EvaluationRecord>& history);
/// The convergence figure (common/gnuplot.h, stem `convergence`, data
/// convergenceData): every candidate, the failed ones marked, and the best so
/// far against the evaluation, under `title`; a log cost axis when the
/// costs span more than a decade and are all positive, else a linear one.
common::Figure convergenceFigure(const std::vector<EvaluationRecord>& history,
                                 const std::string& title);

/// The search's part of a speed's summary.json: the study, the speed, the
/// algorithm and its budget, and the best and start evaluations of `search`,
/// the best set being `best_params`.
nlohmann::json searchSummary(const Study& study, double speed, const SpeedSearch& search,
                             const controller::FsmParams& best_params);
/// Adds the acceptance runs' metrics to `summary` and, when analysed, the
/// spectral radii.
void addAcceptanceSummary(const Study& study, const AcceptanceResult& acceptance,
                          nlohmann::json& summary);

/// comparison.md of one speed: the start set `start` against the best set,
/// their costs (from `search.summary`, the search's part of summary.json),
/// their acceptance runs and radii, and the tuned values.
/// "" when summary.json's best set is feasible (or the summary predates
/// the record); otherwise one sentence saying which constraints it violates
/// and by how much, or why it failed. The console, comparison.md and
/// `hoptune check` flag an infeasible best with it.
std::string infeasibleNote(const nlohmann::json& summary);

/// The violated constraints (g > 0) of evaluation `eval` (1-based, as
/// summary.json's best.eval) in history.csv's text, as best.violations
/// records them: {name: g}. For a summary written before that record.
nlohmann::json violationsFromHistory(const std::string& history_csv, int eval);

std::string comparisonMarkdown(const Study& study, const controller::FsmParams& start,
                               const SpeedOutcome& search, const AcceptanceResult& acceptance);

/// library.md of a gait library, from each speed's summary.json in the
/// order the speeds were tuned: a row per speed in ascending order, the
/// note on radii from a second cloud, and the reach.
std::string libraryMarkdown(const Study& study, const std::vector<SpeedOutcome>& speeds);
/// library.dat: per speed in ascending order its desired and mean speed,
/// RMS error, whether it fell, and the radius with its interval (NaN where
/// there is none).
std::string libraryData(const std::vector<SpeedOutcome>& speeds);
/// The library figure (stem `library`, data libraryData), two panels over
/// the desired speed: the achieved mean speed with its per-hop RMS error
/// as bars against the line achieved = desired, falls marked (the key names
/// the acceptance duration, "fell within 20 s"); and, when some speed has a
/// period-one cycle, the spectral radius (with its interval, when recorded)
/// against the line ρ = 1, which the y range always shows inside the frame
/// (to 1.2 at least, or a log axis when the radii span more than two decades).
common::Figure libraryFigure(const Study& study, const std::vector<SpeedOutcome>& speeds);
/// library_gains.dat: per speed in ascending order, the desired speed and
/// the best value of each tuned parameter in the study's order (a comment
/// line names the columns).
std::string libraryGainsData(const Study& study, const std::vector<SpeedOutcome>& speeds);
/// The library's gains against speed (stem `library_gains`): one panel per
/// tuned parameter, its best value against ẋ_d with the search bounds as
/// dashed lines, the y axis labelled with the key and its unit.
common::Figure libraryGainsFigure(const Study& study, const std::vector<SpeedOutcome>& speeds);

}  // namespace hoptune::optimize
