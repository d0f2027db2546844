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

// x_i ← guess_i for every held coordinate i.
void restoreHeld(::Eigen::VectorXd& x, const ::Eigen::VectorXd& guess,
                 const std::vector<bool>& is_held) {
  for (int i = 0; i < x.size(); ++i)
    if (is_held[static_cast<std::size_t>(i)]) x[i] = guess[i];
}

// Plain iteration x ← P(x) from out.x, the held coordinates reset to the
// guess after each stride, for at most options.pre_iterations strides or
// until the scaled step ‖Δz‖_∞ is at most options.pre_tolerance. Leaves
// the last point in out.x and returns P there (or the failure).
MapResult preIterate(MapPool& pool, const ::Eigen::VectorXd& guess,
                     const std::vector<bool>& is_held, const ::Eigen::VectorXd& inv_scale,
                     const FixedPointOptions& options, FixedPointResult& out) {
  MapResult current = pool.apply(out.x);
  ++out.evaluations;
  for (int k = 0; k < options.pre_iterations && current.ok; ++k) {
    ::Eigen::VectorXd next = current.next;
    restoreHeld(next, guess, is_held);
    const double step = (next - out.x).cwiseProduct(inv_scale).cwiseAbs().maxCoeff();
    out.x = next;
    ++out.pre_iterations;
    current = pool.apply(out.x);
    ++out.evaluations;
    if (step <= options.pre_tolerance) break;
  }
  return current;
}

// The Newton step Δz (scaled) for the residual F = F_s: the least-squares,
// minimum-norm solution of (S − I) Δz = −F over the `free` columns
// (complete orthogonal decomposition with options.rank_threshold), zero on
// the held coordinates, then scaled down to ‖Δz‖_∞ ≤ options.max_step.
// Returns "" or why there is no usable step.
std::string newtonStep(const ::Eigen::MatrixXd& S, const ::Eigen::VectorXd& F,
                       const std::vector<int>& free, const FixedPointOptions& options,
                       ::Eigen::VectorXd& dz) {
  const int n = static_cast<int>(S.rows());
  ::Eigen::MatrixXd A(n, static_cast<int>(free.size()));
  for (std::size_t c = 0; c < free.size(); ++c) {
    A.col(static_cast<int>(c)) = S.col(free[c]);
    A(free[c], static_cast<int>(c)) -= 1.0;
  }
  ::Eigen::CompleteOrthogonalDecomposition<::Eigen::MatrixXd> cod;
  cod.setThreshold(options.rank_threshold);
  cod.compute(A);
  const ::Eigen::VectorXd dz_free = cod.solve(-F);
  dz = ::Eigen::VectorXd::Zero(n);
  for (std::size_t c = 0; c < free.size(); ++c) dz[free[c]] = dz_free[static_cast<int>(c)];
  if (!dz.allFinite()) return "Newton step is not finite";
  const double size = dz.cwiseAbs().maxCoeff();
  if (size > options.max_step) dz *= options.max_step / size;
  if (dz.cwiseAbs().maxCoeff() == 0)
    return "Newton step is zero (the residual is outside the range of S - I)";
  return "";
}

// Backtracking along the step: the first α = 1, 1/2, 1/4, … (at most
// options.max_backtracks halvings) whose point x + α·D·Δz (held coordinates
// reset) maps and meets the Armijo condition ‖F_s‖² ≤ (1 − 2·kArmijo·α)·‖F‖²
// becomes out.x (with its image and period), and F its residual. Returns
// false if none did; `last_failure` is then the last map failure met.
bool lineSearch(MapPool& pool, const ::Eigen::VectorXd& dz, const ::Eigen::VectorXd& guess,
                const std::vector<bool>& is_held, const ::Eigen::VectorXd& inv_scale,
                const FixedPointOptions& options, ::Eigen::VectorXd& F, FixedPointResult& out,
                std::string& last_failure) {
  const double f2 = F.squaredNorm();
  double alpha = 1.0;
  for (int b = 0; b <= options.max_backtracks; ++b, alpha *= 0.5) {
    ::Eigen::VectorXd x_try = out.x + alpha * dz.cwiseProduct(pool.scales());
    restoreHeld(x_try, guess, is_held);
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
      return true;
    }
  }
  return false;
}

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
  const MapResult current = preIterate(pool, guess, is_held, inv_scale, options, out);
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
    std::ostringstream msg;
    if (out.residual <= options.tolerance) {
      out.converged = true;
      msg << "converged: scaled residual " << out.residual << " <= " << options.tolerance;
      out.message = msg.str();
      return out;
    }
    if (out.iterations >= options.max_iterations) {
      msg << "no convergence in " << options.max_iterations << " Newton iterations (residual "
          << out.residual << ")";
      out.message = msg.str();
      return out;
    }
    pool.setPhase("Newton iteration " + std::to_string(out.iterations + 1) + "/" +
                  std::to_string(options.max_iterations) + ": Jacobian columns");
    const JacobianResult jac = finiteDifferenceJacobian(pool, out.x, options.fd_epsilon);
    out.evaluations += jac.evaluations;
    if (!jac.ok) {
      out.message = "Newton Jacobian failed: " + jac.failure;
      return out;
    }
    ::Eigen::VectorXd dz;
    out.message = newtonStep(jac.scaled, F, free, options, dz);
    if (!out.message.empty()) return out;
    std::string last_failure;
    const bool accepted =
        lineSearch(pool, dz, guess, is_held, inv_scale, options, F, out, last_failure);
    ++out.iterations;
    if (!accepted) {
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
