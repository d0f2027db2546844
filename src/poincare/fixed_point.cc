#include "poincare/fixed_point.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/QR>

#include "poincare/jacobian.h"

namespace hoptune::poincare {

namespace {

constexpr double kArmijo = 1e-4;  // Sufficient-decrease constant (the usual choice).

}  // namespace

FixedPointResult findFixedPoint(MapPool& pool, const ::Eigen::VectorXd& guess,
                                const FixedPointOptions& options) {
  const int n = pool.dimension();
  if (guess.size() != n) {
    std::ostringstream msg;
    msg << "findFixedPoint: guess has " << guess.size() << " coordinates, the map has " << n;
    throw std::invalid_argument(msg.str());
  }
  std::vector<bool> is_held(static_cast<std::size_t>(n), false);
  for (const auto& name : options.held) is_held[static_cast<std::size_t>(pool.indexOf(name))] = true;
  std::vector<int> free;
  for (int i = 0; i < n; ++i)
    if (!is_held[static_cast<std::size_t>(i)]) free.push_back(i);
  const ::Eigen::VectorXd inv_scale = pool.scales().cwiseInverse();

  FixedPointResult out;
  out.held = options.held;
  out.x = guess;

  auto restoreHeld = [&](::Eigen::VectorXd& x) {
    for (int i = 0; i < n; ++i)
      if (is_held[static_cast<std::size_t>(i)]) x[i] = guess[i];
  };

  // Plain iteration.
  MapResult current = pool.apply(out.x);
  ++out.evaluations;
  for (int k = 0; k < options.pre_iterations && current.ok; ++k) {
    ::Eigen::VectorXd next = current.next;
    restoreHeld(next);
    const double step = (next - out.x).cwiseProduct(inv_scale).cwiseAbs().maxCoeff();
    out.x = next;
    ++out.pre_iterations;
    current = pool.apply(out.x);
    ++out.evaluations;
    if (step <= options.pre_tolerance) break;
  }
  if (!current.ok) {
    out.message = "map failed at the " +
                  std::string(out.pre_iterations == 0 ? "guess" : "pre-iterated point") + ": " +
                  current.failure;
    return out;
  }
  ::Eigen::VectorXd F = (current.next - out.x).cwiseProduct(inv_scale);
  out.image = current.next;
  out.period = current.period;
  out.residual = F.cwiseAbs().maxCoeff();
  out.residual_history.push_back(out.residual);

  if (free.empty() && out.residual > options.tolerance) {
    out.message = "every state is held: nothing to solve for";
    return out;
  }
  while (true) {
    if (out.residual <= options.tolerance) {
      out.converged = true;
      std::ostringstream msg;
      msg << "converged: scaled residual " << out.residual << " <= " << options.tolerance;
      out.message = msg.str();
      return out;
    }
    if (out.iterations >= options.max_iterations) {
      std::ostringstream msg;
      msg << "no convergence in " << options.max_iterations << " Newton iterations (residual "
          << out.residual << ")";
      out.message = msg.str();
      return out;
    }
    const JacobianResult jac = finiteDifferenceJacobian(pool, out.x, options.fd_epsilon);
    out.evaluations += jac.evaluations;
    if (!jac.ok) {
      out.message = "Newton Jacobian failed: " + jac.failure;
      return out;
    }
    ::Eigen::MatrixXd A(n, static_cast<int>(free.size()));
    for (std::size_t c = 0; c < free.size(); ++c) {
      A.col(static_cast<int>(c)) = jac.scaled.col(free[c]);
      A(free[c], static_cast<int>(c)) -= 1.0;
    }
    ::Eigen::CompleteOrthogonalDecomposition<::Eigen::MatrixXd> cod;
    cod.setThreshold(options.rank_threshold);
    cod.compute(A);
    const ::Eigen::VectorXd dz_free = cod.solve(-F);
    ::Eigen::VectorXd dz = ::Eigen::VectorXd::Zero(n);
    for (std::size_t c = 0; c < free.size(); ++c) dz[free[c]] = dz_free[static_cast<int>(c)];
    if (!dz.allFinite()) {
      out.message = "Newton step is not finite";
      return out;
    }
    const double size = dz.cwiseAbs().maxCoeff();
    if (size > options.max_step) dz *= options.max_step / size;
    if (dz.cwiseAbs().maxCoeff() == 0) {
      out.message = "Newton step is zero (the residual is outside the range of S - I)";
      return out;
    }

    const double f2 = F.squaredNorm();
    double alpha = 1.0;
    bool accepted = false;
    std::string last_failure;
    for (int b = 0; b <= options.max_backtracks; ++b, alpha *= 0.5) {
      ::Eigen::VectorXd x_try = out.x + alpha * dz.cwiseProduct(pool.scales());
      restoreHeld(x_try);
      const MapResult r = pool.apply(x_try);
      ++out.evaluations;
      if (!r.ok) {
        last_failure = r.failure;
        continue;
      }
      ::Eigen::VectorXd F_try = (r.next - x_try).cwiseProduct(inv_scale);
      if (F_try.squaredNorm() <= (1 - 2 * kArmijo * alpha) * f2) {
        out.x = x_try;
        out.image = r.next;
        out.period = r.period;
        F = F_try;
        accepted = true;
        break;
      }
    }
    ++out.iterations;
    if (!accepted) {
      std::ostringstream msg;
      msg << "line search failed after " << options.max_backtracks << " halvings (residual "
          << out.residual << ")";
      if (!last_failure.empty()) msg << "; last map failure: " << last_failure;
      out.message = msg.str();
      return out;
    }
    out.residual = F.cwiseAbs().maxCoeff();
    out.residual_history.push_back(out.residual);
  }
}

}  // namespace hoptune::poincare
