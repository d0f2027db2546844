#pragma once
/// @file
/// Floquet multipliers of a fixed point of a return map: the eigenvalues of
/// the Jacobian ∂P/∂x at x*, with their eigenvectors named after the states,
/// a classification of each and a stability verdict.
///
/// Method. The eigen-decomposition is taken of the scaled Jacobian
/// S = D⁻¹ J D, D = diag(scales) (same eigenvalues as J), with
/// `::Eigen::EigenSolver<::Eigen::MatrixXd>` (its `info()` is checked). An
/// eigenvector v_s of S is normalized so that its largest component, in
/// modulus, is exactly 1 (real and positive); v = D v_s is the same direction
/// in the units of the states. Components of v_s are comparable with each
/// other (each is in units of its state's scale), so "the largest named
/// components" of a mode are taken from v_s. Multipliers are sorted by
/// modulus, largest first; a complex pair is listed with the positive
/// imaginary part first.
///
/// Neutral directions. Some maps have multipliers that are exactly 1 by
/// construction and say nothing about stability:
/// - an autonomous conservative system (a SLIP hopper, a passive walker
///   without impacts) keeps its energy E, so ∇E·J = ∇E: one multiplier is 1
///   and its eigenvector points along the family of periodic orbits of
///   different energy (label "energy");
/// - a section state that includes a free phase, or a coordinate the map
///   ignores, gives a multiplier 1 (or 0) the same way (label "phase").
/// Set `expected_neutral` to the number of such multipliers. The analysis then
/// takes the `expected_neutral` multipliers nearest to 1 + 0i; each within
/// `neutral_tolerance` of it is classified `neutral (<label>)` and is left
/// out of the verdict, which is computed from `spectral_radius_excluding_neutral`,
/// the largest modulus among the others. An expected neutral multiplier that
/// is not within the tolerance is not excluded, and a warning says so: it is
/// either a modelling error (the map is not conservative) or a bad Jacobian.
/// With `expected_neutral = 0` (default) nothing is excluded.
///
/// Verdict: stable if ρ_excl < 1 − marginal_tolerance, unstable if
/// ρ_excl > 1 + marginal_tolerance, marginal otherwise (then the
/// finite-difference Jacobian cannot decide; look at the step-size study).

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hoptune::poincare {

enum class MultiplierKind { kStable, kMarginal, kUnstable, kNeutral };
enum class Verdict { kStable, kMarginal, kUnstable };

/// "stable", "marginal", "unstable".
const char* toString(Verdict verdict);

struct FloquetOptions {
  /// Multipliers expected at exactly 1 (see the file comment), ≥ 0.
  int expected_neutral = 0;
  /// What the neutral direction is, for the report: "energy", "phase", ...
  std::string neutral_label = "energy";
  /// |λ − 1| below which an expected neutral multiplier is accepted as such.
  /// Chosen: a central-difference Jacobian of a smooth simulated map is good
  /// to about 1e-6…1e-8; 1e-4 leaves room for a piecewise-smooth one.
  double neutral_tolerance = 1e-4;
  /// Half-width of the "marginal" band of the verdict around |λ| = 1 (chosen,
  /// same reasoning as neutral_tolerance).
  double marginal_tolerance = 1e-4;
  /// Named components listed per eigenvector (largest first), ≥ 1.
  int named_components = 3;
};

/// One component of a scaled eigenvector, with the name of its state.
struct NamedComponent {
  std::string name;
  int index = -1;
  std::complex<double> value;  ///< Component of the normalized scaled eigenvector.
};

struct Multiplier {
  std::complex<double> value;  ///< λ.
  double modulus = 0;          ///< |λ|.
  MultiplierKind kind = MultiplierKind::kStable;
  std::string label;           ///< "stable", "unstable", "marginal" or "neutral (<label>)".
  ::Eigen::VectorXcd vector_scaled;  ///< Eigenvector of S, max |component| = 1 (real, > 0).
  ::Eigen::VectorXcd vector;         ///< D·vector_scaled, in the units of the states.
  std::vector<NamedComponent> largest;  ///< Largest components of vector_scaled.
};

struct FloquetResult {
  bool ok = false;
  std::string failure;
  std::vector<Multiplier> multipliers;  ///< Sorted by modulus, largest first.
  double spectral_radius = 0;           ///< max |λ| over all multipliers.
  double spectral_radius_excluding_neutral = 0;  ///< max |λ| over the non-neutral ones.
  int dominant = -1;          ///< Index of the largest non-neutral multiplier (−1: none).
  int neutral_expected = 0;
  int neutral_found = 0;
  Verdict verdict = Verdict::kMarginal;
  std::vector<std::string> warnings;
  /// Columns: the scaled eigenvectors in sorted order (the modal basis V).
  ::Eigen::MatrixXcd modal_basis;
  /// V⁻¹ (its rows are left eigenvectors); empty when V is too ill-conditioned
  /// (a defective or nearly defective Jacobian).
  ::Eigen::MatrixXcd modal_inverse;
  double modal_condition = 0;  ///< 2-norm condition number of V.
};

/// Floquet analysis of a scaled Jacobian S = D⁻¹ J D (JacobianResult::scaled)
/// of a map with these state scales and names.
FloquetResult floquetAnalysis(const ::Eigen::MatrixXd& scaled_jacobian,
                              const ::Eigen::VectorXd& scales,
                              const std::vector<std::string>& names,
                              const FloquetOptions& options = {});

/// Eigenvalues of a real matrix sorted as above (modulus, then imaginary part,
/// then real part, descending). Empty if the eigensolver fails.
std::vector<std::complex<double>> sortedEigenvalues(const ::Eigen::MatrixXd& matrix);

}  // namespace hoptune::poincare
