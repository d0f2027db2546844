#include "optimize/search/evaluation_ledger.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hoptune::optimize::search {

EvaluationLedger::EvaluationLedger(const Problem& problem, const Settings& settings,
                                   const BatchObserver& on_batch)
    : problem_(problem),
      settings_(settings),
      on_batch_(on_batch),
      budget_(settings.max_evaluations),
      best_x_(problem.initial) {}

std::vector<Evaluation> EvaluationLedger::evaluate(std::vector<std::vector<double>> batch) {
  const int count = static_cast<int>(batch.size());
  if (count == 0) return {};
  if (count > remaining()) {
    throw std::logic_error("search: a batch of " + std::to_string(count) +
                           " candidates exceeds the remaining budget of " +
                           std::to_string(remaining()));
  }
  for (auto& candidate : batch) {
    for (double& u : candidate) u = std::clamp(u, 0.0, 1.0);
  }
  std::vector<Evaluation> results = problem_.evaluate(batch);
  // Counted as soon as the evaluator returned: these candidates were spent
  // even if the checks below reject what came back.
  evaluations_ += count;
  ++batches_;
  if (static_cast<int>(results.size()) != count) {
    throw std::runtime_error("search: the evaluator returned " + std::to_string(results.size()) +
                             " results for " + std::to_string(count) + " candidates");
  }
  for (int i = 0; i < count; ++i) {
    const Evaluation& e = results[i];
    if (static_cast<int>(e.constraints.size()) != problem_.num_constraints) {
      throw std::runtime_error("search: candidate " + std::to_string(i) + " of a batch has " +
                               std::to_string(e.constraints.size()) +
                               " constraint values, the problem declares " +
                               std::to_string(problem_.num_constraints));
    }
    bool finite = std::isfinite(e.objective);
    for (double g : e.constraints) finite = finite && std::isfinite(g);
    if (!finite) {
      throw std::runtime_error("search: candidate " + std::to_string(i) +
                               " of a batch has a non-finite objective or constraint "
                               "(failed candidates need a finite penalty)");
    }
  }
  for (int i = 0; i < count; ++i) {
    if (results[i].failed) ++failed_;
    if (isBetter(results[i])) {
      have_best_ = true;
      best_x_ = batch[i];
      best_ = results[i];
    }
  }
  if (on_batch_) on_batch_(batch, results);
  return results;
}

double EvaluationLedger::squaredViolation(const Evaluation& e) {
  double sum = 0;
  for (double g : e.constraints) {
    const double v = std::max(0.0, g);
    sum += v * v;
  }
  return sum;
}

double EvaluationLedger::penalized(const Evaluation& e) const {
  return e.objective + settings_.penalty_weight * squaredViolation(e);
}

bool EvaluationLedger::isFeasible(const Evaluation& e) const {
  return std::all_of(e.constraints.begin(), e.constraints.end(),
                     [&](double g) { return g <= settings_.constraint_tolerance; });
}

bool EvaluationLedger::isBetter(const Evaluation& e) const {
  if (!have_best_) return true;
  const bool feasible = isFeasible(e);
  const bool best_feasible = isFeasible(best_);
  if (feasible != best_feasible) return feasible;
  if (feasible) return e.objective < best_.objective;
  const double violation = squaredViolation(e);
  const double best_violation = squaredViolation(best_);
  if (violation != best_violation) return violation < best_violation;
  return e.objective < best_.objective;
}

Result EvaluationLedger::result(const std::string& stop_reason, bool budget_exhausted) const {
  Result r;
  r.best = best_x_;
  r.best_objective = have_best_ ? best_.objective : std::numeric_limits<double>::infinity();
  r.best_constraints = best_.constraints;
  r.feasible = have_best_ && isFeasible(best_);
  r.evaluations = evaluations_;
  r.batches = batches_;
  r.failed_evaluations = failed_;
  r.budget_exhausted = budget_exhausted;
  r.stop_reason = stop_reason;
  return r;
}

}  // namespace hoptune::optimize::search
