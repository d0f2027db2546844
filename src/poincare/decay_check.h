#pragma once
/// @file
/// Confirms a Floquet prediction by direct simulation: perturb the fixed
/// point along the dominant eigenvector and measure how fast the perturbation
/// decays (or grows), stride by stride, against the predicted |λ_max|.
///
/// Method. The start is z_0 = z* ± a·u (scaled coordinates, both signs by
/// default), u = Re(v_s)/‖Re(v_s)‖_∞ with v_s the scaled eigenvector of the
/// dominant non-neutral multiplier (floquet.h) and a = `amplitude`. The map
/// is iterated and δ_k = D⁻¹(x_k − x*) recorded until `strides`, a map
/// failure, |δ| below `floor` (it has reached the noise of x* and of the map)
/// or above `ceiling` (it has left the linear regime).
///
/// Two norms are reported:
/// - the modal norm ‖c_k‖₂, c_k = V⁻¹ δ_k with the neutral modes' entries
///   zeroed (V = modal basis). For the linearized map, c_k = Λ^k c_0, and the
///   start has modal coordinates only on the dominant mode (and its conjugate),
///   so ‖c_k‖ = |λ_max|^k ‖c_0‖ exactly, even for a complex pair, whose
///   state-norm decay oscillates. This is `measured`.
/// - the scaled state norm ‖δ_k‖₂ (neutral components projected out likewise):
///   `measured_state_norm`. Equal to the modal one up to the oscillation of a
///   complex pair and to the other modes.
/// Each is a per-stride ratio, the geometric mean (d_K/d_0)^(1/K) over the
/// K strides used, averaged in the logarithm over the trajectories; `fitted`
/// is exp of the least-squares slope of log d_k against k (modal norm).
///
/// Neutral modes: with a neutral (energy) multiplier, the dominant
/// non-neutral eigenvector is orthogonal to the left neutral eigenvector
/// (∇E), so the perturbation keeps the energy to first order and decays back
/// to x*; its second-order energy change moves the orbit along the family by
/// O(a²), which the projection removes from the measured deviations.

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/floquet.h"
#include "poincare/map_pool.h"

namespace hoptune::poincare {

struct DecayOptions {
  double amplitude = 1e-4;  ///< Initial perturbation a, scaled ∞-norm, > 0.
  int strides = 10;         ///< Strides per trajectory, ≥ 1.
  double floor = 1e-8;      ///< Stop below this scaled deviation (noise).
  double ceiling = 1e-1;    ///< Stop above this scaled deviation (nonlinear).
  bool both_signs = true;   ///< Also run the −a·u trajectory.
};

struct DecayTrajectory {
  double sign = 1;                      ///< +1 or −1.
  bool ok = false;
  std::string failure;                  ///< A map failure or "no stride above the floor".
  std::vector<double> deviation;        ///< Scaled state norm d_k, k = 0 … (all recorded).
  std::vector<double> modal_deviation;  ///< Modal norm, same strides.
  /// The iterates x_k themselves [units of x], same strides: the points of
  /// the return map x_k → x_{k+1} that the report plots.
  std::vector<::Eigen::VectorXd> points;
  int strides_used = 0;                 ///< K: strides between floor and ceiling.
  double measured = 0;                  ///< (modal d_K / d_0)^(1/K).
  double measured_state_norm = 0;       ///< (state d_K / d_0)^(1/K).
};

struct DecayCheck {
  bool ok = false;
  std::string failure;
  std::complex<double> dominant;   ///< The dominant non-neutral multiplier.
  double predicted = 0;            ///< |dominant|.
  double measured = 0;             ///< Per-stride ratio, modal norm.
  double measured_state_norm = 0;  ///< Per-stride ratio, scaled state norm.
  double fitted = 0;               ///< exp(slope of the log-linear fit), modal norm.
  double relative_error = 0;       ///< |measured − predicted| / predicted.
  bool modal = false;              ///< False if no modal basis: modal norm = state norm.
  ::Eigen::VectorXd direction;     ///< a·D·u: the + perturbation in state units.
  std::vector<DecayTrajectory> trajectories;
};

/// Runs the check at a fixed point with its Floquet analysis. Does not throw
/// for map failures (they are in the result).
DecayCheck checkDecay(MapPool& pool, const ::Eigen::VectorXd& fixed_point,
                      const FloquetResult& floquet, const DecayOptions& options = {});

}  // namespace hoptune::poincare
