#pragma once
/// @file
/// Step-size study of a finite-difference Jacobian: the Jacobian at two
/// relative steps ε and k·ε (k = 10 by default) and how much they, and their
/// multipliers, disagree.
///
/// For a smooth map both are accurate and the disagreement is tiny (it is the
/// O(h²) truncation error of the larger step). A large disagreement means the
/// map is not smooth at that scale: integrator noise (ε too small), a kink of
/// a piecewise-smooth map, such as a saturating valve or the 0.5 ms controller
/// clock (ε too large), or a nearby switching surface. Then neither Jacobian
/// should be trusted; a decay check (decay_check.h) confirms or refutes the
/// multipliers by direct simulation.
///
/// Measures (S = D⁻¹ J D, the scaled Jacobians):
/// - matrix_disagreement = max_ij |S(ε)_ij − S(kε)_ij| / max_ij |S(ε)_ij|;
/// - multiplier_disagreement = max_i |λ_i(ε) − λ'_i(kε)| / ρ(ε), where λ'_i
///   is the multiplier of S(kε) nearest to λ_i (greedy matching in sorted
///   order) and ρ the spectral radius: relative to the size of the spectrum;
/// - spectral_radius_disagreement = |ρ(ε) − ρ(kε)| / ρ(ε).

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/jacobian.h"
#include "poincare/map_pool.h"

namespace hoptune::poincare {

struct StepSizeStudy {
  bool ok = false;
  std::string failure;
  JacobianResult small;  ///< At ε.
  JacobianResult large;  ///< At k·ε.
  std::vector<std::complex<double>> small_multipliers;  ///< Sorted (floquet.h).
  std::vector<std::complex<double>> large_multipliers;
  double matrix_disagreement = 0;
  double multiplier_disagreement = 0;
  double spectral_radius_disagreement = 0;
};

/// Compares two Jacobians of the same map at the same point (pure).
StepSizeStudy compareJacobians(JacobianResult small, JacobianResult large);

/// Computes the Jacobians at ε and factor·ε in one parallel batch and compares them.
StepSizeStudy stepSizeStudy(MapPool& pool, const ::Eigen::VectorXd& x, double epsilon,
                            double factor = 10.0);

}  // namespace hoptune::poincare
