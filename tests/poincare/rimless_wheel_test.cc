// Validation 1: the rimless wheel, whose return map is known in closed form.
// With ω the angular velocity just after impact and K = 4 (g/l) sin α sin γ,
// energy conservation in stance and θ̇⁺ = cos(2α) θ̇⁻ at impact give
//   P(ω) = cos 2α · sqrt(ω² + K),
// with the fixed point ω* = cos 2α sqrt(K / (1 − cos² 2α)) and the multiplier
// P'(ω*) = cos² 2α exactly (Coleman, Chatterjee & Ruina 1997; Drake's
// rimless_wheel test checks the same fixed point).
#include <cmath>

#include <gtest/gtest.h>

#include "poincare/poincare.h"
#include "validation_models.h"

namespace hoptune::poincare::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

AnalysisOptions options() {
  AnalysisOptions o;
  // Integrator tolerance 1e-12 → map noise ~1e-12; ε = 1e-4 of the 1 rad/s
  // scale balances that noise (1e-12/1e-4 = 1e-8) against the O(h²)
  // truncation error (also ~1e-8).
  o.epsilon = 1e-4;
  return o;
}

class RimlessWheelTest : public ::testing::TestWithParam<RimlessWheelParams> {};

TEST_P(RimlessWheelTest, FixedPointAndMultiplierAreAnalytic) {
  const RimlessWheelParams p = GetParam();
  MapPool pool([p] { return std::make_unique<RimlessWheelMap>(p); });
  const double omega_star = rimlessWheelFixedPoint(p);
  const double lambda = rimlessWheelMultiplier(p);
  // Start 30 % above ω*; Newton in the rolling regime.
  const LimitCycleReport r = analyzeLimitCycle(pool, ::Eigen::VectorXd::Constant(1, 1.3 * omega_star), options());
  ASSERT_TRUE(r.ok) << r.failure;
  // Fixed point: Newton to a residual of 1e-10, and the map is accurate to
  // ~1e-12 (integrator tolerance); 1e-9 leaves a margin of 10.
  EXPECT_NEAR(r.fixed_point.x[0], omega_star, 1e-9);
  // Multiplier: the FD Jacobian is good to ~1e-8 (see options()); the issue
  // asks for 1e-6.
  ASSERT_EQ(r.floquet.multipliers.size(), 1u);
  EXPECT_NEAR(r.floquet.multipliers[0].value.real(), lambda, 1e-6);
  EXPECT_EQ(r.floquet.multipliers[0].value.imag(), 0.0);
  EXPECT_EQ(r.floquet.verdict, Verdict::kStable);
  // Step-size study (ε = 1e-4 against 1e-3): a smooth map agrees to the
  // truncation error of the larger step, ~1e-6.
  ASSERT_TRUE(r.step_study.ok);
  EXPECT_LT(r.step_study.matrix_disagreement, 1e-5);
  EXPECT_LT(r.step_study.multiplier_disagreement, 1e-5);
  // Decay check: a 1-D map decays exactly at P' up to its curvature: the
  // perturbation of 1e-4 gives a relative error ~1e-4 · P''/P' ≲ 1e-4.
  ASSERT_TRUE(r.decay.ok) << r.decay.failure;
  EXPECT_NEAR(r.decay.measured, lambda, 1e-3 * lambda);
  // Period: the stance time is positive and finite (no closed form used).
  EXPECT_GT(r.fixed_point.period, 0.0);
}

INSTANTIATE_TEST_SUITE_P(
    Slopes, RimlessWheelTest,
    ::testing::Values(RimlessWheelParams{},  // Drake's defaults: α = π/8, γ = 0.08 → λ = 1/2
                      RimlessWheelParams{kPi / 6, 0.2, 1.0, 9.81}),  // λ = 1/4 (chosen)
    [](const ::testing::TestParamInfo<RimlessWheelParams>& info) {
      return info.index == 0 ? std::string("DrakeDefaults") : std::string("SixSpokes");
    });

TEST(RimlessWheelMapTest, RollingBackIsAFailureNotAnException) {
  // Too slow to pass over the stance foot: θ̇ reaches zero before the next spoke.
  RimlessWheelMap map;
  const MapResult r = guardedApply(map, ::Eigen::VectorXd::Constant(1, 0.5));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("rolled back"), std::string::npos) << r.failure;
  EXPECT_FALSE(guardedApply(map, ::Eigen::VectorXd::Constant(1, -1.0)).ok);
}

TEST(RimlessWheelMapTest, MapMatchesTheClosedForm) {
  // P(ω) = cos 2α sqrt(ω² + K): a direct check of the simulated map (to the
  // integrator accuracy, 1e-12 relative, with margin).
  const RimlessWheelParams p;
  RimlessWheelMap map(p);
  const double K = 4 * p.gravity / p.leg_length * std::sin(p.alpha) * std::sin(p.slope);
  for (double omega : {1.0, 1.5, 3.0}) {
    const MapResult r = guardedApply(map, ::Eigen::VectorXd::Constant(1, omega));
    ASSERT_TRUE(r.ok) << r.failure;
    EXPECT_NEAR(r.next[0], std::cos(2 * p.alpha) * std::sqrt(omega * omega + K), 1e-10);
  }
}

}  // namespace
}  // namespace hoptune::poincare::testing
