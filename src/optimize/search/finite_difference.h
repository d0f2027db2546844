#pragma once
/// @file
/// Finite-difference gradient of the objective and Jacobian of the
/// constraints in the box [0,1]^n, from one batch of stencil points. This is
/// what the Ipopt refinement hands to Ipopt as first derivatives.
///
/// For coordinate j with step h:
/// - forward:  ∂f/∂u_j ≈ (f(u + h e_j) − f(u)) / h, error O(h);
/// - central:  ∂f/∂u_j ≈ (f(u + h e_j) − f(u − h e_j)) / 2h, error O(h²);
/// - a step that would leave the box is mirrored: forward uses u − h e_j
///   (backward difference) when u_j + h > 1; central falls back to the
///   one-sided difference that stays inside.
/// The step actually used is (u_j ± h) − u_j in floating point, so that the
/// difference quotient divides by the true distance between the points.

#include <vector>

#include "optimize/search/search.h"

namespace hoptune::optimize::search {

class FiniteDifference {
 public:
  /// `step` in (0, 0.5) so that one side of every coordinate stays inside.
  /// Throws std::invalid_argument otherwise.
  FiniteDifference(int dimension, double step, bool central);

  /// The points to evaluate around `x` (which need not be evaluated again:
  /// the base value is passed to assemble()), in a fixed order.
  std::vector<std::vector<double>> stencil(const std::vector<double>& x) const;

  /// Gradient of the objective (size n) and Jacobian of the constraints
  /// (m × n, row-major: jacobian[i·n + j] = ∂g_i/∂u_j) from the evaluation at
  /// `x` and the evaluations of stencil(x), in its order.
  void assemble(const std::vector<double>& x, const Evaluation& base,
                const std::vector<Evaluation>& stencil_values, std::vector<double>& gradient,
                std::vector<double>& jacobian) const;

  /// Number of stencil points at `x` (n for forward differences; 2 per
  /// interior coordinate and 1 per coordinate near a bound for central).
  int stencilSize(const std::vector<double>& x) const;

 private:
  /// One coordinate's plan: the points u + plus·e_j and u + minus·e_j, where
  /// a zero offset means the base point itself.
  struct Plan {
    double plus = 0;
    double minus = 0;
  };
  Plan plan(double u) const;

  int dimension_;
  double step_;
  bool central_;
};

}  // namespace hoptune::optimize::search
