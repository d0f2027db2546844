#pragma once
/// @file
/// Limit-cycle analysis of a return map, start to finish, and its JSON report.
///
/// `analyzeLimitCycle` runs, on a MapPool (one map per OpenMP thread):
///  1. findFixedPoint from a guess (fixed_point.h): optional plain iteration,
///     then damped least-squares Newton, with held states;
///  2. the central-difference Jacobian at x* with relative step ε and, for the
///     step-size study, at factor·ε, in one parallel batch (jacobian.h,
///     step_size_study.h);
///  3. the Floquet multipliers of the Jacobian at ε, with named eigenvectors,
///     neutral (energy) multipliers and the verdict (floquet.h);
///  4. the decay check: the predicted |λ_max| against the per-stride ratio of
///     a perturbation along the dominant eigenvector, simulated (decay_check.h).
/// Each step is also usable on its own. The basin estimate (basin.h) is not
/// part of it, since it is far more expensive; its table has its own JSON.
///
/// Every number in the report depends only on the map and the options, not
/// on the number of threads (map_pool.h).
///
/// To analyse a known point without searching, set
/// `fixed_point.max_iterations = 0` and `require_convergence = false`; the
/// report then gives its residual.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "poincare/basin.h"
#include "poincare/decay_check.h"
#include "poincare/fixed_point.h"
#include "poincare/floquet.h"
#include "poincare/jacobian.h"
#include "poincare/map_pool.h"
#include "poincare/return_map.h"
#include "poincare/step_size_study.h"

namespace hoptune::poincare {

struct AnalysisOptions {
  FixedPointOptions fixed_point;
  /// Go on to the Jacobian only if the fixed point converged.
  bool require_convergence = true;
  /// Above this scaled residual the fixed-point search found no cycle, and
  /// the analysis stops there (no Jacobian, multipliers or decay check),
  /// saying so in `failure`: they would describe a point off any orbit.
  /// Infinity (default): go on regardless (the linearization at the last
  /// point is then reported as such).
  double linearize_below_residual = std::numeric_limits<double>::infinity();
  /// Relative finite-difference step of the reported Jacobian (h_j = ε·scale_j).
  double epsilon = 1e-5;
  /// The step-size study's second Jacobian is at factor·ε; ≤ 0 or 1 skips it.
  double step_study_factor = 10.0;
  FloquetOptions floquet;
  bool check_decay = true;
  DecayOptions decay;
};

struct LimitCycleReport {
  bool ok = false;              ///< Fixed point (if required), Jacobian and Floquet all succeeded.
  std::string failure;          ///< The first step that failed, and why.
  /// The analysis stopped after the fixed-point search because its residual
  /// was above AnalysisOptions::linearize_below_residual.
  bool skipped_without_cycle = false;
  std::vector<std::string> names;
  ::Eigen::VectorXd scales;
  int threads = 1;              ///< OpenMP threads of the Jacobian batch (information only).
  FixedPointResult fixed_point;
  JacobianResult jacobian;      ///< At ε.
  bool step_study_done = false;
  StepSizeStudy step_study;     ///< ε against factor·ε.
  FloquetResult floquet;        ///< Of `jacobian`.
  bool decay_done = false;
  DecayCheck decay;
};

LimitCycleReport analyzeLimitCycle(MapPool& pool, const ::Eigen::VectorXd& guess,
                                   const AnalysisOptions& options = {});

/// The report as JSON: states (name, scale), fixed point (named), period,
/// residual, Newton history, Jacobian (physical and scaled), multipliers
/// (re, im, modulus, class, named eigenvectors), spectral radius with and
/// without neutral multipliers, verdict, dominant eigenvector (named),
/// step-size disagreement, predicted and measured decay. Non-finite numbers
/// are written as null.
nlohmann::json toJson(const LimitCycleReport& report);

/// {name: value} for a state vector (non-finite values as null).
nlohmann::json namedJson(const ::Eigen::VectorXd& v, const std::vector<std::string>& names);
/// A matrix as an array of rows (non-finite values as null).
nlohmann::json matrixJson(const ::Eigen::MatrixXd& m);

/// The basin table as JSON (axes, fixed point, counts, one entry per start).
nlohmann::json toJson(const BasinTable& table, const std::vector<std::string>& names);

}  // namespace hoptune::poincare
