#pragma once
/// @file
/// Fixed point x* = P(x*) of a return map: optional plain iteration from a
/// guess (which converges onto a stable orbit), then damped Newton on
/// F(x) = P(x) − x with the central-difference Jacobian.
///
/// Newton works in the scaled coordinates z = D⁻¹ x (D = diag(scales)), with
/// F_s = D⁻¹ (P(x) − x) and the scaled Jacobian S = D⁻¹ J D. Each step solves
///   (S − I) Δz ≈ −F_s
/// in the least-squares, minimum-norm sense (Eigen's
/// CompleteOrthogonalDecomposition with a relative rank threshold), over the
/// coordinates that are not held. This handles:
/// - held states: `held` names coordinates kept at their guess values (the
///   columns of S − I for them are dropped; all n equations are kept, so the
///   system is over-determined and is solved by least squares). Use it for a
///   conservative system, where the fixed points form a one-parameter family
///   and one multiplier is 1: hold the energy-like coordinate (e.g. the
///   forward speed or the apex height of a SLIP hopper) to pick one member of
///   the family. Hold a phase coordinate the same way.
/// - a singular direction that is not held: S − I has a singular value near
///   zero along it; the rank threshold drops it and the step has no component
///   there (minimum norm), so Newton converges to a nearby member of the family.
/// The step is capped at `max_step` (scaled ∞-norm) and damped by
/// backtracking (Armijo condition on ‖F_s‖²; a failed map evaluation also
/// halves the step), so a guess far from x* or near a failure boundary
/// (a fall) is tolerated.
///
/// The residual is ‖F_s‖_∞ = max_i |P_i(x) − x_i| / scale_i.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/map_pool.h"

namespace hoptune::poincare {

struct FixedPointOptions {
  /// Strides of plain iteration x ← P(x) before Newton, ≥ 0. Held states are
  /// reset to the guess after each stride.
  int pre_iterations = 0;
  /// Plain iteration stops early when the scaled step ‖Δz‖_∞ is below this.
  double pre_tolerance = 1e-8;
  /// Newton iterations, ≥ 0 (each costs 2n + 1 or more map applications).
  int max_iterations = 30;
  /// Converged when the scaled residual ‖F_s‖_∞ is at or below this.
  double tolerance = 1e-10;
  /// Relative finite-difference step of the Newton Jacobian (jacobian.h).
  double fd_epsilon = 1e-5;
  /// Largest Newton step, scaled ∞-norm.
  double max_step = 0.5;
  /// Step halvings tried per Newton iteration.
  int max_backtracks = 12;
  /// Relative rank threshold of the least-squares solve. Chosen: above the
  /// ~1e-8 finite-difference error of a neutral multiplier, below any
  /// multiplier that is really distinct from 1.
  double rank_threshold = 1e-7;
  /// Names of states held at their guess values.
  std::vector<std::string> held;
};

struct FixedPointResult {
  bool converged = false;
  std::string message;        ///< Why it stopped.
  ::Eigen::VectorXd x;        ///< Best point found (the fixed point when converged).
  ::Eigen::VectorXd image;    ///< P(x).
  double period = 0;          ///< Return time at x [s].
  double residual = 0;        ///< ‖D⁻¹(P(x) − x)‖_∞.
  std::vector<double> residual_history;  ///< After pre-iteration and each Newton step.
  int pre_iterations = 0;     ///< Plain strides done.
  int iterations = 0;         ///< Newton iterations done.
  int evaluations = 0;        ///< Map applications in total.
  std::vector<std::string> held;
};

/// Finds a fixed point near `guess`. Throws std::invalid_argument for a held
/// name that is not a state, or a guess of the wrong size; a map failure is a
/// result (converged = false, message says where).
FixedPointResult findFixedPoint(MapPool& pool, const ::Eigen::VectorXd& guess,
                                const FixedPointOptions& options = {});

}  // namespace hoptune::poincare
