#include "poincare/jacobian.h"

#include <cmath>
#include <sstream>

namespace hoptune::poincare {

std::vector<JacobianResult> finiteDifferenceJacobians(MapPool& pool, const ::Eigen::VectorXd& x,
                                                      const std::vector<double>& epsilons) {
  const int n = pool.dimension();
  const int m = static_cast<int>(epsilons.size());
  std::vector<JacobianResult> out(static_cast<std::size_t>(m));
  if (x.size() != n || !x.allFinite()) {
    for (auto& r : out) r.failure = "Jacobian: the state is non-finite or of the wrong size";
    return out;
  }
  // Evaluation index: ((e·n) + j)·2 + side, side 0 = +h, 1 = −h.
  std::vector<::Eigen::VectorXd> points;
  points.reserve(static_cast<std::size_t>(2 * n * m));
  for (int e = 0; e < m; ++e) {
    JacobianResult& r = out[static_cast<std::size_t>(e)];
    r.epsilon = epsilons[static_cast<std::size_t>(e)];
    r.steps = r.epsilon * pool.scales();
    for (int j = 0; j < n; ++j) {
      for (int side = 0; side < 2; ++side) {
        ::Eigen::VectorXd p = x;
        p[j] += side == 0 ? r.steps[j] : -r.steps[j];
        points.push_back(std::move(p));
      }
    }
  }
  const std::vector<MapResult> results = pool.applyAll(points);

  for (int e = 0; e < m; ++e) {
    JacobianResult& r = out[static_cast<std::size_t>(e)];
    r.evaluations = 2 * n;
    if (!(std::isfinite(r.epsilon) && r.epsilon > 0)) {
      r.failure = "Jacobian: epsilon must be positive and finite";
      continue;
    }
    r.jacobian.resize(n, n);
    r.period_gradient.resize(n);
    r.ok = true;
    for (int j = 0; j < n && r.ok; ++j) {
      // Effective step: the difference of the perturbed arguments as stored
      // in floating point, which is not exactly 2h when x_j ≫ h.
      const double x_plus = x[j] + r.steps[j];
      const double x_minus = x[j] - r.steps[j];
      const double two_h = x_plus - x_minus;
      for (int side = 0; side < 2; ++side) {
        const MapResult& q = results[static_cast<std::size_t>((e * n + j) * 2 + side)];
        if (!q.ok) {
          std::ostringstream msg;
          msg << "Jacobian (eps " << r.epsilon << "): column '" << pool.names()[j] << "', "
              << (side == 0 ? "+h" : "-h") << " side failed: " << q.failure;
          r.failure = msg.str();
          r.ok = false;
          break;
        }
      }
      if (!r.ok) break;
      const MapResult& plus = results[static_cast<std::size_t>((e * n + j) * 2)];
      const MapResult& minus = results[static_cast<std::size_t>((e * n + j) * 2 + 1)];
      r.jacobian.col(j) = (plus.next - minus.next) / two_h;
      r.period_gradient[j] = (plus.period - minus.period) / two_h;
    }
    if (!r.ok) {
      r.jacobian.resize(0, 0);
      r.period_gradient.resize(0);
      continue;
    }
    const ::Eigen::VectorXd& s = pool.scales();
    r.scaled = s.cwiseInverse().asDiagonal() * r.jacobian * s.asDiagonal();
  }
  return out;
}

JacobianResult finiteDifferenceJacobian(MapPool& pool, const ::Eigen::VectorXd& x,
                                        double epsilon) {
  return finiteDifferenceJacobians(pool, x, {epsilon}).front();
}

}  // namespace hoptune::poincare
