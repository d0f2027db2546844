// Validation 2: the simplest walking model of Garcia, Chatterjee, Ruina and
// Coleman (ASME J. Biomech. Eng. 120, 1998). At slope γ = 0.009 the stable
// long-period gait has, just after heelstrike,
//   (θ, θ̇) = (0.20031090, −0.19983247)   (paper, 8 decimals)
// and the eigenvalues of its return map are −0.1901 ± 0.5576i
// (|λ| ≈ 0.589; paper, 4 decimals). The period-one gait loses stability
// through λ = −1 (period doubling) near γ ≈ 0.0151.
#include <cmath>

#include <gtest/gtest.h>

#include "poincare/poincare.h"
#include "validation_models.h"

namespace hoptune::poincare::testing {
namespace {

MapFactory walker(double slope) {
  return [slope] { return std::make_unique<SimplestWalkerMap>(SimplestWalkerParams{slope}); };
}

AnalysisOptions options() {
  AnalysisOptions o;
  // Scales are 0.1 rad and 0.1 rad/s, so h = 1e-5: the map noise (~1e-12)
  // over h is 1e-7, the O(h²) truncation error is below that.
  o.epsilon = 1e-4;
  return o;
}

const ::Eigen::Vector2d kLongPeriodGuess(0.2, -0.2);  // the paper's initial guess

TEST(SimplestWalkerTest, LongPeriodGaitMatchesGarcia1998) {
  MapPool pool(walker(0.009));
  const LimitCycleReport r = analyzeLimitCycle(pool, kLongPeriodGuess, options());
  ASSERT_TRUE(r.ok) << r.failure;
  // Published to 8 decimals: rounding leaves ±5e-9; our fixed point is good
  // to ~1e-10 (Newton residual and integrator), so 1e-8 is the honest bound.
  EXPECT_NEAR(r.fixed_point.x[0], 0.20031090, 1e-8);
  EXPECT_NEAR(r.fixed_point.x[1], -0.19983247, 1e-8);
  ASSERT_EQ(r.floquet.multipliers.size(), 2u);
  // Published to 4 decimals: ±5e-5 rounding, plus the FD Jacobian's ~1e-7.
  const std::complex<double> lambda = r.floquet.multipliers[0].value;
  EXPECT_NEAR(lambda.real(), -0.1901, 1e-4);
  EXPECT_NEAR(lambda.imag(), 0.5576, 1e-4);
  EXPECT_EQ(r.floquet.multipliers[1].value, std::conj(lambda));
  EXPECT_NEAR(r.floquet.spectral_radius, 0.589, 5e-4);  // 3 decimals
  EXPECT_EQ(r.floquet.verdict, Verdict::kStable);
  // Step-size study at ε = 1e-4 and 1e-3: the map is smooth, the matrices
  // agree to the larger step's truncation error (measured ~6e-5).
  ASSERT_TRUE(r.step_study.ok);
  EXPECT_LT(r.step_study.matrix_disagreement, 1e-3);
  EXPECT_LT(r.step_study.multiplier_disagreement, 1e-3);
  // Decay check: a 1e-5 rad perturbation along Re(v) decays at |λ| per
  // stride; the modal norm is exact for the linearization, so what remains is
  // the curvature of the map at this amplitude (~1e-5 relative, measured).
  ASSERT_TRUE(r.decay.ok) << r.decay.failure;
  EXPECT_NEAR(r.decay.measured, r.decay.predicted, 1e-3 * r.decay.predicted);
  // The state norm oscillates with the complex pair; over 10 strides the
  // geometric mean is still within 1 %.
  EXPECT_NEAR(r.decay.measured_state_norm, r.decay.predicted, 1e-2 * r.decay.predicted);
}

TEST(SimplestWalkerTest, ScuffingCrossingIsIgnored) {
  // One crossing of φ − 2θ = 0 from above near mid-stance is foot scuffing;
  // the heelstrike is the later crossing from below with θ < 0.
  SimplestWalkerMap map;
  const MapResult r = guardedApply(map, ::Eigen::Vector2d(0.20031090, -0.19983247));
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(map.lastScuffs(), 1);
  EXPECT_GT(r.period, 3.0);  // a long-period step, not the scuff at mid-stance
  EXPECT_NEAR(r.next[0], 0.20031090, 1e-7);
}

// Continuation in γ from the γ = 0.009 gait; returns ρ at each slope.
std::vector<LimitCycleReport> continuation(const std::vector<double>& slopes) {
  std::vector<LimitCycleReport> out;
  ::Eigen::VectorXd x = kLongPeriodGuess;
  AnalysisOptions o = options();
  o.check_decay = false;
  o.step_study_factor = 0;
  for (double gamma : slopes) {
    MapPool pool(walker(gamma));
    out.push_back(analyzeLimitCycle(pool, x, o));
    if (out.back().ok) x = out.back().fixed_point.x;
  }
  return out;
}

TEST(SimplestWalkerTest, PeriodOneGaitLosesStabilityThroughMinusOne) {
  const std::vector<LimitCycleReport> r = continuation({0.009, 0.012, 0.0145, 0.0157});
  for (const auto& report : r) ASSERT_TRUE(report.ok) << report.failure;
  EXPECT_LT(r[2].floquet.spectral_radius, 1.0);
  EXPECT_EQ(r[2].floquet.verdict, Verdict::kStable);
  EXPECT_GT(r[3].floquet.spectral_radius, 1.0);
  EXPECT_EQ(r[3].floquet.verdict, Verdict::kUnstable);
  // Through −1: at γ = 0.0157 the dominant multiplier is real and < −1.
  const std::complex<double> dominant = r[3].floquet.multipliers[0].value;
  EXPECT_EQ(dominant.imag(), 0.0);
  EXPECT_LT(dominant.real(), -1.0);
}

TEST(SimplestWalkerTest, PeriodDoublingIsNearGamma0151) {
  // Bisection on ρ(γ) − 1 between 0.0145 (stable) and 0.0157 (unstable), with
  // continuation from the last stable gait: 6 halvings give ±1e-5.
  double lo = 0.0145, hi = 0.0157;
  ::Eigen::VectorXd x;
  {
    const auto r = continuation({0.009, 0.012, lo});
    ASSERT_TRUE(r.back().ok);
    x = r.back().fixed_point.x;
  }
  AnalysisOptions o = options();
  o.check_decay = false;
  o.step_study_factor = 0;
  for (int k = 0; k < 6; ++k) {
    const double mid = 0.5 * (lo + hi);
    MapPool pool(walker(mid));
    const LimitCycleReport r = analyzeLimitCycle(pool, x, o);
    ASSERT_TRUE(r.ok) << r.failure;
    if (r.floquet.spectral_radius < 1) {
      lo = mid;
      x = r.fixed_point.x;
    } else {
      hi = mid;
    }
  }
  // Garcia et al. give γ ≈ 0.0151 (4 decimals: ±5e-5 rounding); we find
  // 0.01509. The issue accepts ±5e-4; 1e-4 is the published rounding plus
  // the bisection's ±1e-5, with margin.
  RecordProperty("gamma_period_doubling", std::to_string(0.5 * (lo + hi)));
  EXPECT_NEAR(0.5 * (lo + hi), 0.0151, 1e-4);
}

}  // namespace
}  // namespace hoptune::poincare::testing
