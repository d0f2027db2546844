#pragma once
/// @file
/// Least-squares (regression) linearization of a return map over a cloud of
/// perturbed states, for maps that are only piecewise smooth at the scale of
/// a finite-difference step.
///
/// Why. Kenken's stride map runs a controller sampled every 0.5 ms, which
/// dates lift-off and touchdown to its sample. The map therefore jumps by one
/// sample's worth of motion across thin bands of state space, and a
/// central difference with steps of 1e-5 (jacobian.h) measures either the
/// smooth part or a jump, depending on which band the step straddles. Newton
/// cannot drive P(x) − x below the size of those jumps, so no fixed point is
/// certified and a Jacobian at the settled point is not trustworthy. The
/// remedy used on data from walking robots and people (empirical Floquet
/// analysis: Hurmuzlu & Basdogan, J. Biomech. Eng. 116 (1994) 30–36;
/// Dingwell & Kang, J. Biomech. Eng. 129 (2007) 586–593) is to fit the
/// linear map over perturbations much larger than the jitter:
///
///   z' ≈ c + S (z − z̄),   z = D⁻¹x scaled, D = diag(scales),
///
/// by least squares over 2N strides started at z̄ ± a·d_k, d_k uniform in the
/// unit hypercube (antithetic pairs, which cancel the map's curvature in S as
/// a central difference does). S estimates the multipliers of the gait at the
/// scale a; the jumps appear as the fit's residual, which is reported per
/// state. The affine fit also gives the fixed point of the averaged map,
/// ẑ* = z̄ + (I − S)⁻¹ (c − z̄).
///
/// Uncertainty. The spectral radius of S is resampled by the bootstrap over
/// the pairs (each pair is kept together), which gives a percentile interval
/// ρ ∈ [lower, upper]. A claim "ρ < 1" should be made on `upper`.
///
/// Held coordinates. Coordinates that the section fixes (for Kenken the
/// estimator offsets, exactly 0 at every controller sample) have a constant
/// output. Their rows of the Jacobian are 0, so they add only zero
/// multipliers and their columns do not change the others: they are not
/// perturbed, their rows and columns of S are 0, and the fit has that many
/// fewer unknowns. `constantCoordinates` finds them on a settled orbit.
///
/// Reduced map. When the map's image carries coordinates that jump at the
/// scale of any useful amplitude (for Kenken the swinging leg's joint rates
/// at the section, which the servo loop and the sample dating of lift-off
/// make jump by about 1 rad/s), their rows of S are noise, and noise rows make
/// spurious multipliers far outside the unit circle. `states` then names the
/// coordinates of a reduced map: only they are perturbed, and the
/// multipliers are those of their block of S. The others are assumed slaved
/// to them (set afresh each stride by the fast servo and hydraulic
/// dynamics), which only holds after a stride, so with `lead` = 1 every
/// start first runs one stride and the fit uses the pairs that follow, where
/// the other coordinates are what the dynamics made them (the empirical
/// Floquet analysis of gait data fits exactly such stride-to-stride pairs).
/// The bootstrap then resamples whole antithetic pairs of starts.
///
/// Determinism. The cloud is drawn on the calling thread from a seeded
/// 64-bit Mersenne Twister (bits turned into doubles here, not by a standard
/// distribution, whose algorithm is implementation-defined); the strides run
/// in parallel on the pool, each writing its own slot; the fit and the
/// bootstrap are serial. The result is the same for any thread count.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/map_pool.h"

namespace hoptune::poincare {

struct RegressionOptions {
  /// Half-width a of the cloud in scaled units: z̄_i ± a for coordinate i,
  /// (0, 10]. Chosen: 0.2 of the map's state scales (for Kenken 1 cm of apex
  /// height, 0.2 m/s of speed, 0.02 rad of pitch), several times the jitter
  /// of its sampled controller and well inside the recovery region.
  double amplitude = 0.2;
  /// Antithetic pairs N (2N strides); 0: twice the free (not held)
  /// coordinates. The slopes come from the N differences of the pairs, so
  /// N must be at least free + 1.
  int pairs = 0;
  std::uint64_t seed = 1;
  int bootstrap = 400;      ///< Bootstrap resamples of the pairs, [0, 100000].
  double confidence = 0.9;  ///< Two-sided level of the radius interval, (0, 1).
  /// Reduced map: the coordinates that are perturbed and fitted (names of
  /// the map's states). Empty: every coordinate that is not held. See
  /// "Reduced map" in the file comment.
  std::vector<std::string> states;
  /// Strides each start runs before its first recorded pair, [0, 20]. With
  /// lead > 0 the fitted inputs are the states the map itself produced, not
  /// the designed cloud.
  int lead = 0;
  /// Pairs (x_j, x_{j+h}) recorded per start after the lead, [1, 20].
  int strides = 1;
  /// Horizon h of the fitted map, [1, 20]: the fit is of the h-stride map
  /// Pʰ, whose Jacobian is Jʰ, and the radius reported is ρ(Sₕ)^(1/h), the
  /// per-stride radius. A contracting perturbation shrinks to ρʰ of the
  /// amplitude, so the verdict "ρ(Sₕ) < 1" is taken 1 − ρʰ from its
  /// threshold instead of 1 − ρ; the map's jitter accumulates over the h
  /// strides (up to the orbit's own spread), so which horizon estimates best
  /// is a matter of data, not of construction. The explained variance of a
  /// contracting state falls with h (its image is mostly jitter), so
  /// min_explained is usually 0 with h > 1; every fit is then adequate, so
  /// an amplitude ladder (gait_stability.h) stops at its first rung.
  int horizon = 1;
  /// The fit describes the map only if it explains at least this fraction
  /// of the variance of every fitted state over the data, [0, 1). Chosen:
  /// 0.5, more signal than jumps; below it the map is dominated by its
  /// discontinuities at this amplitude and the multipliers say little.
  double min_explained = 0.5;
};

struct RegressionResult {
  bool ok = false;
  std::string failure;
  ::Eigen::VectorXd center;          ///< x̄, the cloud's centre [units of x].
  std::vector<bool> held;            ///< Coordinates not perturbed (see file comment).
  double amplitude = 0;
  std::uint64_t seed = 0;
  int pairs = 0;
  /// Strides in the cloud (starts × strides per start). Each was simulated
  /// once, by this call or, for `reused` of them, by an earlier cloud.
  int evaluations = 0;
  /// Strides of `evaluations` taken from a StrideCache instead of simulated.
  int reused = 0;
  std::vector<int> fitted;           ///< Indices of the perturbed and fitted coordinates.
  int lead = 0;
  int strides = 1;
  int horizon = 1;                   ///< h: `scaled` and `jacobian` are of Pʰ.
  int rows = 0;                      ///< Stride pairs in the fit.
  /// 2-norm condition number of the fitted inputs (the design without its
  /// constant column). Large (say > 30) when the fitted states are nearly
  /// functions of each other over the data: then choose fewer of them.
  double design_condition = 0;
  ::Eigen::MatrixXd scaled;          ///< S of Pʰ (dimensionless); zero columns outside `fitted`.
  ::Eigen::MatrixXd jacobian;        ///< D S D⁻¹ of Pʰ, in the units of the states.
  ::Eigen::VectorXd image_center;    ///< c: the fitted Pʰ(x̄) [units of x].
  /// x̂* of the affine fit [units of x] (a fixed point of Pʰ, as a period-one
  /// cycle is); empty if I − S is singular.
  ::Eigen::VectorXd fixed_point;
  /// Whether x̂* lies within the range the fitted inputs cover, in every
  /// fitted state: the fit then interpolates at the fixed point instead of
  /// extrapolating to it.
  bool fixed_point_inside = false;
  /// RMS of the fit's residual per output, scaled: the part of the stride the
  /// linear map does not explain (the sampled controller's jumps, curvature).
  ::Eigen::VectorXd residual_rms;
  /// Fraction of each output's variance the fit explains (1: all); NaN for
  /// an output that does not vary.
  ::Eigen::VectorXd explained;
  /// Every fitted state's explained variance is at least min_explained.
  bool fit_adequate = false;
  double min_explained = 0;          ///< The threshold used.
  /// Per stride: ρ(S)^(1/h), S's block on `fitted` (ρ(S) itself for h = 1).
  double spectral_radius = 0;
  double radius_lower = 0;           ///< Bootstrap percentile interval of the radius (per stride).
  double radius_upper = 0;
  double confidence = 0;
  int bootstrap = 0;
};

/// The strides of earlier clouds, by their exact start, for fits that draw
/// some of the same starts again. The cloud's directions are the first rows
/// of one seeded stream, so a cloud of 2N pairs at the same centre,
/// amplitude and seed starts with the N pairs of the cloud of N; an
/// amplitude ladder re-run with more pairs (gait_stability.h, a second
/// cloud) then needs only the new pairs simulated. A stride map is a pure
/// function (return_map.h), so a reused stride is the one the map would
/// give again, bit for bit, and the fit does not change.
///
/// Valid for one map only: keep a cache with the MapPool it was filled from.
/// Only trajectories whose every stride succeeded are kept.
class StrideCache {
 public:
  /// The strides run from `start` (start first), at least `length` + 1
  /// states of them; null if none were kept.
  const std::vector<::Eigen::VectorXd>* find(const ::Eigen::VectorXd& start, int length) const;
  /// Keeps `trajectory` (its first state is the start), unless a longer
  /// one from the same start is kept already.
  void insert(std::vector<::Eigen::VectorXd> trajectory);
  int size() const { return static_cast<int>(trajectories_.size()); }

 private:
  // Keyed by the bit patterns of the start, so equal means identical input.
  std::map<std::vector<std::uint64_t>, std::vector<::Eigen::VectorXd>> trajectories_;
};

/// Coordinates whose value is the same, to `tolerance` in scaled units, at
/// every point of `points` (the states of a settled orbit).
std::vector<bool> constantCoordinates(const std::vector<::Eigen::VectorXd>& points,
                                      const ::Eigen::VectorXd& scales, double tolerance = 1e-12);

/// Fits the map's linearization around x̄ = `center` (see the file comment).
/// `held` may be empty (nothing held). Never throws for a failed stride: a
/// failure anywhere in the cloud makes the result !ok and names the stride,
/// because a cloud that leaves the basin does not measure the gait.
/// Throws std::invalid_argument for invalid options, naming the field.
/// With a `cache`, starts it holds are not simulated again, and the
/// trajectories of the new starts are added to it.
RegressionResult regressionJacobian(MapPool& pool, const ::Eigen::VectorXd& center,
                                    const std::vector<bool>& held,
                                    const RegressionOptions& options = {},
                                    StrideCache* cache = nullptr);

}  // namespace hoptune::poincare
