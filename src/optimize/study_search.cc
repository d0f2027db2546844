#include "optimize/study_search.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <utility>

#include "common/progress.h"
#include "common/text.h"
#include "optimize/candidate_evaluator.h"
#include "optimize/search/search.h"

namespace hoptune::optimize {
namespace {

using Clock = std::chrono::steady_clock;

/// Live progress on stderr: one rewritten line on a terminal, a line per
/// ten evaluations otherwise (CI logs).
class Progress {
 public:
  Progress(bool on, std::string label, int budget)
      : on_(on), tty_(isatty(fileno(stderr))), label_(std::move(label)), budget_(budget),
        start_(Clock::now()) {}

  /// After `done` evaluations, `simulated` of them simulated (the others
  /// answered by the checkpoint, which the ETA does not count).
  void update(int done, int simulated, double best, int failed) {
    if (!on_) return;
    const double el = std::chrono::duration<double>(Clock::now() - start_).count();
    // Evaluations answered by the checkpoint cost nothing: the rate is
    // that of the simulated ones.
    const double eta = common::etaSeconds(el, simulated, simulated + budget_ - done);
    if (!tty_ && done % 10 != 0 && done != budget_) return;
    std::fprintf(stderr, "%sstudy %s: eval %d/%d | best penalized cost %s | failed %d | %s elapsed, ETA %s%s",
                 tty_ ? "\r" : "", label_.c_str(), done, budget_,
                 common::tableNumber(best, "%.5g").c_str(), failed, common::hms(el).c_str(),
                 common::hms(eta).c_str(), tty_ ? "   " : "\n");
    std::fflush(stderr);
  }
  /// Ends the rewritten line.
  void done() {
    if (on_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool on_, tty_;
  std::string label_;
  int budget_;
  Clock::time_point start_;
};

/// Scores batches of candidates of one speed: from the checkpoint where it
/// holds them, otherwise by simulation (in parallel), checkpointing each
/// candidate as soon as it completes.
class CheckpointedScorer {
 public:
  CheckpointedScorer(const Study& study, const controller::FsmParams& start,
                     const CandidateEvaluator& evaluator, StudyCheckpoint& checkpoint,
                     double speed, std::function<void(int)> after_checkpoint)
      : study_(study), start_(start), evaluator_(evaluator), checkpoint_(checkpoint),
        speed_key_(speedKey(speed)), after_checkpoint_(std::move(after_checkpoint)) {}

  /// The evaluations of the candidates `us` (unit box), in their order.
  std::vector<EvaluationRecord> score(const std::vector<std::vector<double>>& us) {
    // Between batches: every evaluation so far is in the checkpoint.
    if (common::stopRequested()) {
      checkpoint_.save();  // so that --resume finds it, even before any evaluation
      throw common::StopRequested(
          "stopped during the search after " + std::to_string(checkpoint_.size()) +
          " evaluations, all in " + checkpoint_.path() + "; continue with --resume");
    }
    std::vector<EvaluationRecord> recs(us.size());
    std::vector<int> todo;
    for (size_t i = 0; i < us.size(); ++i) {
      if (const EvaluationRecord* r = checkpoint_.find(speed_key_, candidateKey(us[i])))
        recs[i] = *r;
      else
        todo.push_back(static_cast<int>(i));
    }
    if (todo.empty()) return recs;
    std::vector<controller::FsmParams> cands;
    for (int i : todo) cands.push_back(applyValues(study_, start_, toPhysical(study_, us[i])));
    evaluator_.evaluate(cands, [&](int j, const CandidateScore& c) {
      recs[todo[j]] = makeEvaluationRecord(us[todo[j]], c, study_.algorithm.penalty_weight);
      checkpoint_.add(speed_key_, recs[todo[j]]);
      checkpoint_.save();
      ++simulated_;
      if (after_checkpoint_) after_checkpoint_(checkpoint_.size());
    });
    return recs;
  }

  /// Candidates simulated so far.
  int simulated() const { return simulated_; }

 private:
  const Study& study_;
  const controller::FsmParams& start_;
  const CandidateEvaluator& evaluator_;
  StudyCheckpoint& checkpoint_;
  std::string speed_key_;
  std::function<void(int)> after_checkpoint_;
  int simulated_ = 0;
};

/// The search layer's settings of the study's algorithm section.
search::Settings searchSettings(const AlgorithmSpec& a) {
  search::Settings settings;
  settings.algorithm = a.name;
  settings.max_evaluations = a.max_evaluations;
  settings.seed = a.seed;
  settings.initial_step = a.initial_step;
  settings.population = a.population;
  settings.x_tolerance = a.x_tolerance;
  settings.f_tolerance = a.f_tolerance;
  settings.penalty_weight = a.penalty_weight;
  settings.ipopt.fd_step = a.fd_step;
  return settings;
}

/// What the search layer sees of an evaluation.
search::Evaluation searchEvaluation(const EvaluationRecord& r) {
  search::Evaluation e;
  e.objective = r.cost;
  e.constraints = r.constraints;
  e.failed = r.failed;
  return e;
}

/// The index of the lowest penalized cost in `history` (the first on ties).
std::size_t lowestPenalized(const std::vector<EvaluationRecord>& history) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < history.size(); ++i)
    if (history[i].penalized < history[best].penalized) best = i;
  return best;
}

}  // namespace

SpeedSearch searchSpeed(const Study& study, const controller::FsmParams& start,
                        const sim::ModelParams& model, double speed,
                        const std::vector<double>& u0, StudyCheckpoint& checkpoint,
                        const StudyRunOptions& options) {
  const CandidateEvaluator evaluator(study, start,
                                     makeScenarios(model, study, speed, study.ensemble));
  CheckpointedScorer scorer(study, start, evaluator, checkpoint, speed, options.after_checkpoint);
  Progress progress(options.progress, speedLabel(study, speed), study.algorithm.max_evaluations);
  SpeedSearch s;
  double best_so_far = INFINITY;
  search::Problem problem;
  problem.dimension = static_cast<int>(study.parameters.size());
  problem.num_constraints = evaluator.numConstraints();
  problem.initial = u0;
  problem.evaluate = [&](const std::vector<std::vector<double>>& us) {
    std::vector<search::Evaluation> evs;
    for (const EvaluationRecord& r : scorer.score(us)) {
      s.history.push_back(r);
      s.failed += r.failed;
      best_so_far = std::min(best_so_far, r.penalized);
      progress.update(static_cast<int>(s.history.size()), scorer.simulated(), best_so_far,
                      s.failed);
      evs.push_back(searchEvaluation(r));
    }
    return evs;
  };
  const search::Result result = search::runSearch(problem, searchSettings(study.algorithm));
  progress.done();
  s.start = scorer.score({u0}).front();
  s.best = lowestPenalized(s.history);
  s.simulated = scorer.simulated();
  s.stop_reason = result.stop_reason;
  s.constraint_names = evaluator.constraintNames();
  return s;
}

}  // namespace hoptune::optimize
