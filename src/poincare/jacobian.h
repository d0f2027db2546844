#pragma once
/// @file
/// Central-difference Jacobian of a return map, columns in parallel.
///
///   ∂P/∂x_j ≈ (P(x + h_j e_j) − P(x − h_j e_j)) / (2 h_j),   h_j = ε·scale_j.
///
/// The truncation error is O(h²) and the round-off/integrator noise term is
/// O(noise/h), so ε has an optimum that depends on how smooth the map is. For
/// a simulated hybrid map the useful window is narrow (on a hopping robot's
/// apex map the slope was stable only with integrator accuracy near 1e-9
/// and relative steps between 1e-7 and 1e-5, and useless with fixed steps):
/// always look at a step-size study (step_size_study.h) before trusting the
/// multipliers.
///
/// All 2n evaluations (and 2n per extra ε) form one parallel batch; each
/// column is assembled from its own two results, in index order, so the
/// matrix is bitwise the same for any thread count.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/map_pool.h"

namespace hoptune::poincare {

struct JacobianResult {
  bool ok = false;
  std::string failure;       ///< Which evaluation failed and why, when !ok.
  double epsilon = 0;        ///< Relative step ε.
  ::Eigen::VectorXd steps;   ///< h_j = ε·scale_j [unit of x_j].
  ::Eigen::MatrixXd jacobian;  ///< J_ij = ∂P_i/∂x_j, in the units of the states.
  ::Eigen::MatrixXd scaled;    ///< D⁻¹ J D with D = diag(scales): dimensionless.
  ::Eigen::RowVectorXd period_gradient;  ///< ∂T/∂x_j [s per unit of x_j].
  int evaluations = 0;         ///< Map applications used.
};

/// Jacobian at x with relative step ε (h_j = ε·scale_j).
JacobianResult finiteDifferenceJacobian(MapPool& pool, const ::Eigen::VectorXd& x,
                                        double epsilon);

/// Jacobians at x for several ε in one parallel batch (one result per ε, in order).
std::vector<JacobianResult> finiteDifferenceJacobians(MapPool& pool, const ::Eigen::VectorXd& x,
                                                      const std::vector<double>& epsilons);

}  // namespace hoptune::poincare
