#pragma once
/// @file
/// The one path from an algorithm to the caller's evaluator: it clamps the
/// candidates into the box, counts them against the budget, checks what the
/// evaluator returns, keeps the best candidate and calls the observer.
/// Internal to the search layer; every algorithm file evaluates through it.

#include <limits>
#include <string>
#include <vector>

#include "optimize/search/search.h"

namespace hoptune::optimize::search {

class EvaluationLedger {
 public:
  /// Keeps references: `problem`, `settings` and `on_batch` must outlive it.
  EvaluationLedger(const Problem& problem, const Settings& settings,
                   const BatchObserver& on_batch);

  /// Candidates that may still be evaluated.
  int remaining() const { return budget_ - evaluations_; }
  int evaluations() const { return evaluations_; }

  /// Evaluates the batch (each coordinate clamped into [0,1] first; an
  /// algorithm may step outside by round-off) and returns the results in
  /// order. Throws std::logic_error if the batch is larger than remaining()
  /// (an algorithm wrapper must never ask for it), std::runtime_error if the
  /// evaluator returns the wrong number of results or constraint values, or
  /// a non-finite value.
  std::vector<Evaluation> evaluate(std::vector<std::vector<double>> batch);

  /// f + w·Σ max(0, g_i)², the objective of algorithms without constraints.
  double penalized(const Evaluation& e) const;

  /// The result so far, with the given stop reason.
  Result result(const std::string& stop_reason, bool budget_exhausted) const;

 private:
  /// Σ max(0, g_i)².
  static double squaredViolation(const Evaluation& e);
  bool isFeasible(const Evaluation& e) const;
  /// True if `e` should replace the current best (see Result::best).
  bool isBetter(const Evaluation& e) const;

  const Problem& problem_;
  const Settings& settings_;
  const BatchObserver& on_batch_;
  int budget_;
  int evaluations_ = 0;
  int batches_ = 0;
  int failed_ = 0;
  bool have_best_ = false;
  std::vector<double> best_x_;
  Evaluation best_;
};

}  // namespace hoptune::optimize::search
