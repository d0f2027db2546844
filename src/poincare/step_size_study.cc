#include "poincare/step_size_study.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "poincare/floquet.h"

namespace hoptune::poincare {

StepSizeStudy compareJacobians(JacobianResult small, JacobianResult large) {
  StepSizeStudy s;
  s.small = std::move(small);
  s.large = std::move(large);
  if (!s.small.ok || !s.large.ok) {
    s.failure = !s.small.ok ? s.small.failure : s.large.failure;
    return s;
  }
  if (s.small.scaled.rows() != s.large.scaled.rows() ||
      s.small.scaled.cols() != s.large.scaled.cols()) {
    s.failure = "step-size study: Jacobians of different sizes";
    return s;
  }
  const double tiny = std::numeric_limits<double>::min();
  const double norm = s.small.scaled.cwiseAbs().maxCoeff();
  s.matrix_disagreement =
      (s.small.scaled - s.large.scaled).cwiseAbs().maxCoeff() / std::max(norm, tiny);

  s.small_multipliers = sortedEigenvalues(s.small.scaled);
  s.large_multipliers = sortedEigenvalues(s.large.scaled);
  if (s.small_multipliers.empty() || s.large_multipliers.empty()) {
    s.failure = "step-size study: EigenSolver did not converge";
    return s;
  }
  const double rho_small = std::abs(s.small_multipliers.front());
  const double rho_large = std::abs(s.large_multipliers.front());
  std::vector<bool> used(s.large_multipliers.size(), false);
  double worst = 0;
  for (const auto& a : s.small_multipliers) {
    std::size_t best = 0;
    double best_distance = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < s.large_multipliers.size(); ++j) {
      if (used[j]) continue;
      const double d = std::abs(a - s.large_multipliers[j]);
      if (d < best_distance) {
        best_distance = d;
        best = j;
      }
    }
    used[best] = true;
    worst = std::max(worst, best_distance);
  }
  s.multiplier_disagreement = worst / std::max(rho_small, tiny);
  s.spectral_radius_disagreement = std::abs(rho_small - rho_large) / std::max(rho_small, tiny);
  s.ok = true;
  return s;
}

StepSizeStudy stepSizeStudy(MapPool& pool, const ::Eigen::VectorXd& x, double epsilon,
                            double factor) {
  std::vector<JacobianResult> j = finiteDifferenceJacobians(pool, x, {epsilon, factor * epsilon});
  return compareJacobians(std::move(j[0]), std::move(j[1]));
}

}  // namespace hoptune::poincare
