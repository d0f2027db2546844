#pragma once
/// @file
/// The search of one speed of a study: the study's algorithm (search.h) over
/// the unit box of its tuned parameters, each candidate scored by the
/// candidate evaluator on the speed's scenarios, or answered from the
/// checkpoint when it holds the candidate already (a resumed run replays the
/// search from the start). Every simulated candidate is checkpointed as soon
/// as it completes. Writes no results file: the runner does
/// (study_runner.h).

#include <cstddef>
#include <string>
#include <vector>

#include "controller/fsm_params.h"
#include "optimize/study.h"
#include "optimize/study_checkpoint.h"
#include "optimize/study_runner.h"
#include "sim/model_params.h"

namespace hoptune::optimize {

/// How the search of one speed went.
struct SpeedSearch {
  /// Every evaluation, in the order the search asked for them.
  std::vector<EvaluationRecord> history;
  /// The start point's evaluation: from the history, or made after the
  /// search when the search never proposed the start point.
  EvaluationRecord start;
  std::size_t best = 0;  ///< Index in `history` of the lowest penalized cost (first on ties).
  int failed = 0;        ///< Failed evaluations in `history`.
  int simulated = 0;     ///< Evaluations simulated, not answered by the checkpoint.
  std::string stop_reason;  ///< search::Result::stop_reason.
  std::vector<std::string> constraint_names;  ///< The evaluator's, in order.
};

/// Searches the tuned parameters of `study` at desired speed `speed` [m/s]
/// from `u0` (in the unit box), the untuned keys from `start`, on `model`
/// and the study's ensemble. Evaluations are looked up in and added to
/// `checkpoint` (saved after every simulated candidate). From `options`
/// only `progress` and `after_checkpoint` are used.
SpeedSearch searchSpeed(const Study& study, const controller::FsmParams& start,
                        const sim::ModelParams& model, double speed,
                        const std::vector<double>& u0, StudyCheckpoint& checkpoint,
                        const StudyRunOptions& options);

}  // namespace hoptune::optimize
