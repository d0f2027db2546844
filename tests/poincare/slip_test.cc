// Validation 3: a conservative SLIP hopper (no losses), apex-to-apex map on
// (y, ẋ). Energy is conserved, so ∇E·J = ∇E and one multiplier is exactly 1,
// with the family of gaits of different energy as its eigenvector. The tool
// must classify it as neutral (energy), leave it out of the verdict and get
// the verdict from the other multiplier. With the parameters of Seyfarth et
// al. 2002 (68° angle of attack) the gait is self-stable at moderate speed
// and flip-unstable (multiplier < −1) above about 5.6 m/s.
#include <cmath>

#include <gtest/gtest.h>

#include "poincare/poincare.h"
#include "validation_models.h"

namespace hoptune::poincare::testing {
namespace {

MapFactory slip() {
  return [] { return std::make_unique<SlipMap>(); };
}

AnalysisOptions options() {
  AnalysisOptions o;
  // Scales 0.1 m and 1 m/s with ε = 1e-4: h = 1e-5 m and 1e-4 m/s, well above
  // the map noise (integrator tolerance 1e-12).
  o.epsilon = 1e-4;
  o.fixed_point.held = {"xdot_apex"};  // pick the member of the family at this speed
  o.floquet.expected_neutral = 1;
  o.floquet.neutral_label = "energy";
  return o;
}

// Apex guess (y, ẋ): ẋ is held, y is solved for.
const ::Eigen::Vector2d guess(double speed) { return {1.0, speed}; }

TEST(SlipTest, EnergyMultiplierIsNeutralAndTheOtherGivesTheVerdict) {
  MapPool pool(slip());
  const LimitCycleReport r = analyzeLimitCycle(pool, guess(4.7), options());
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.fixed_point.x[1], 4.7);  // held exactly
  const FloquetResult& f = r.floquet;
  ASSERT_EQ(f.multipliers.size(), 2u);
  EXPECT_EQ(f.neutral_found, 1);
  EXPECT_TRUE(f.warnings.empty());
  // Sorted by modulus: the neutral one (|λ| = 1) comes first here.
  const Multiplier& neutral = f.multipliers[0];
  const Multiplier& other = f.multipliers[1];
  EXPECT_EQ(neutral.kind, MultiplierKind::kNeutral);
  EXPECT_EQ(neutral.label, "neutral (energy)");
  // Energy is conserved to the integrator accuracy, so the FD multiplier is 1
  // to ~1e-8; the issue asks for 1e-6.
  EXPECT_LT(std::abs(neutral.value - 1.0), 1e-6);
  EXPECT_EQ(f.dominant, 1);
  EXPECT_EQ(f.spectral_radius_excluding_neutral, other.modulus);
  EXPECT_GT(other.modulus, 0.1);  // a meaningful, non-trivial multiplier (≈ 0.52)
  EXPECT_LT(other.modulus, 1.0);
  EXPECT_EQ(f.verdict, Verdict::kStable);
  // All multipliers together have ρ = 1: without the neutral flag the verdict
  // could not be "stable".
  EXPECT_NEAR(f.spectral_radius, 1.0, 1e-6);

  // The non-neutral mode keeps the energy to first order: ∇E·v = 0 with
  // E/m = ẋ²/2 + g y, i.e. g v_y + ẋ v_ẋ = 0 (in state units).
  const double g = SlipParams{}.gravity;
  const std::complex<double> dE = g * other.vector[0] + r.fixed_point.x[1] * other.vector[1];
  EXPECT_LT(std::abs(dE) / (g * std::abs(other.vector[0])), 1e-5);

  // The perturbation along it decays at the predicted rate (projected off
  // the neutral direction, decay_check.h).
  ASSERT_TRUE(r.decay.ok) << r.decay.failure;
  EXPECT_NEAR(r.decay.measured, r.decay.predicted, 1e-3 * r.decay.predicted);
  ASSERT_TRUE(r.step_study.ok);
  EXPECT_LT(r.step_study.matrix_disagreement, 1e-4);
  EXPECT_LT(r.step_study.multiplier_disagreement, 1e-4);
}

TEST(SlipTest, VerdictFromTheOtherMultiplierWhenUnstable) {
  MapPool pool(slip());
  const LimitCycleReport r = analyzeLimitCycle(pool, guess(6.0), options());
  ASSERT_TRUE(r.ok) << r.failure;
  const FloquetResult& f = r.floquet;
  // Now the flip multiplier (< −1) is the largest and the neutral one second.
  ASSERT_EQ(f.multipliers.size(), 2u);
  EXPECT_LT(f.multipliers[0].value.real(), -1.0);
  EXPECT_EQ(f.multipliers[1].kind, MultiplierKind::kNeutral);
  EXPECT_LT(std::abs(f.multipliers[1].value - 1.0), 1e-6);
  EXPECT_EQ(f.dominant, 0);
  EXPECT_EQ(f.verdict, Verdict::kUnstable);
  EXPECT_GT(f.spectral_radius_excluding_neutral, 1.0);
}

TEST(SlipTest, NewtonWithoutHeldStateFindsAMemberOfTheFamily) {
  // Nothing held: S − I is singular along the family; the least-squares step
  // drops that direction and Newton still converges (to some speed).
  MapPool pool(slip());
  AnalysisOptions o = options();
  o.fixed_point.held.clear();
  const LimitCycleReport r = analyzeLimitCycle(pool, ::Eigen::Vector2d(0.96, 4.7), o);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_LE(r.fixed_point.residual, o.fixed_point.tolerance);
  EXPECT_EQ(r.floquet.neutral_found, 1);
  EXPECT_EQ(r.floquet.verdict, Verdict::kStable);
}

TEST(SlipMapTest, MapConservesEnergyAndFailsCleanly) {
  SlipMap map;
  const ::Eigen::Vector2d x(0.98, 4.7);
  const MapResult r = guardedApply(map, x);
  ASSERT_TRUE(r.ok) << r.failure;
  // Integrator tolerance 1e-12 relative over ~100 steps.
  EXPECT_NEAR(map.specificEnergy(r.next), map.specificEnergy(x), 1e-9 * map.specificEnergy(x));
  // An apex below the touchdown height is a failure, not an exception.
  const MapResult low = guardedApply(map, ::Eigen::Vector2d(0.5, 4.7));
  EXPECT_FALSE(low.ok);
  EXPECT_NE(low.failure.find("touchdown height"), std::string::npos);
}

}  // namespace
}  // namespace hoptune::poincare::testing
