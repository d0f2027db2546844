#include "controller/four_bar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hoptune::controller {
namespace {

constexpr double kL = 0.18;  // Table 1 link length [m]
constexpr double kPi = 3.141592653589793238462643383279;

// Closed-form kinematics are a few flops of O(1) quantities; 1e-12 leaves
// three orders of magnitude over double rounding (~1e-16 relative) while
// still catching any formula error.
constexpr double kTol = 1e-12;

TEST(controller_four_bar, StraightLegPointsDown) {
  const VirtualLeg leg = idealForwardKinematics(LegJoints{0.0, 0.0}, kL);
  EXPECT_NEAR(leg.r, 3.0 * kL, kTol);
  EXPECT_NEAR(leg.theta, 0.0, kTol);
}

TEST(controller_four_bar, IdealForwardKinematicsHandValues) {
  // q2 = −π/2: r = l √5, θ = −q1 + atan2(−1, 2).
  const VirtualLeg leg = idealForwardKinematics(LegJoints{0.3, -kPi / 2}, kL);
  EXPECT_NEAR(leg.r, kL * std::sqrt(5.0), kTol);
  EXPECT_NEAR(leg.theta, -0.3 + std::atan2(-1.0, 2.0), kTol);
  // q2 = −2π/3: cos = −1/2 → r = l √3; sin = −√3/2, 2 + cos = 3/2 →
  // atan2 = −atan(1/√3) = −π/6.
  const VirtualLeg folded =
      idealForwardKinematics(LegJoints{0.0, -2.0 * kPi / 3.0}, kL);
  EXPECT_NEAR(folded.r, kL * std::sqrt(3.0), kTol);
  EXPECT_NEAR(folded.theta, -kPi / 6.0, kTol);
}

TEST(controller_four_bar, SignConventions) {
  // conventions.md: hip extension (q1 up) swings the thigh back, so the toe
  // moves behind the hip (θ down); flexing the knee (q2 < 0) shortens the leg.
  const VirtualLeg base = idealForwardKinematics(LegJoints{0.0, -1.0}, kL);
  const VirtualLeg extended = idealForwardKinematics(LegJoints{0.1, -1.0}, kL);
  const VirtualLeg flexed = idealForwardKinematics(LegJoints{0.0, -1.2}, kL);
  EXPECT_LT(extended.theta, base.theta);
  EXPECT_LT(flexed.r, base.r);
  // θ > 0 puts the toe ahead of the hip (x_B > 0) and below it.
  const PlanarPoint p_BT = toePositionInBody(-0.5, -1.0, -1.0, kL);
  EXPECT_GT(p_BT.x, 0.0);
  EXPECT_LT(p_BT.z, 0.0);
  EXPECT_GT(measuredVirtualLeg(-0.5, -1.0, -1.0, kL).theta, 0.0);
}

TEST(controller_four_bar, GeneralForwardKinematicsHandValues) {
  // All straight: toe at (0, −3 l).
  PlanarPoint p = toePositionInBody(0.0, 0.0, 0.0, kL);
  EXPECT_NEAR(p.x, 0.0, kTol);
  EXPECT_NEAR(p.z, -3.0 * kL, kTol);
  // q2 = −π/2, q3 = 0: a1 = 0, a2 = a3 = −π/2 → toe (−2 l, −l).
  p = toePositionInBody(0.0, -kPi / 2, 0.0, kL);
  EXPECT_NEAR(p.x, -2.0 * kL, kTol);
  EXPECT_NEAR(p.z, -kL, kTol);
  // q1 = π/2 (thigh straight back), q2 = q3 = 0: toe (−3 l, 0).
  p = toePositionInBody(kPi / 2, 0.0, 0.0, kL);
  EXPECT_NEAR(p.x, -3.0 * kL, kTol);
  EXPECT_NEAR(p.z, 0.0, kTol);
  const VirtualLeg leg = virtualLegFromToe(PlanarPoint{0.3, -0.4});
  EXPECT_NEAR(leg.r, 0.5, kTol);
  EXPECT_NEAR(leg.theta, std::atan2(0.3, 0.4), kTol);
}

TEST(controller_four_bar, GeneralMatchesIdealWhenQ3EqualsQ2) {
  for (int i = 0; i <= 20; ++i) {
    const double q1 = -1.0 + 0.1 * i;
    for (int j = 0; j <= 28; ++j) {
      const double q2 = -2.8 + 0.1 * j;
      const VirtualLeg ideal = idealForwardKinematics(LegJoints{q1, q2}, kL);
      const VirtualLeg general = measuredVirtualLeg(q1, q2, q2, kL);
      EXPECT_NEAR(general.r, ideal.r, kTol) << "q1=" << q1 << " q2=" << q2;
      EXPECT_NEAR(general.theta, ideal.theta, kTol)
          << "q1=" << q1 << " q2=" << q2;
    }
  }
}

TEST(controller_four_bar, GeneralDiffersWhenSpringStretches) {
  // With q3 ≠ q2 the foot is no longer parallel to the thigh; the measured
  // leg must differ from the ideal one (guards against FK ignoring q3).
  const VirtualLeg ideal = idealForwardKinematics(LegJoints{0.0, -1.0}, kL);
  const VirtualLeg general = measuredVirtualLeg(0.0, -1.0, -1.3, kL);
  EXPECT_GT(std::abs(general.r - ideal.r) + std::abs(general.theta - ideal.theta),
            1e-3);
}

TEST(controller_four_bar, InverseOfForwardOverWorkspace) {
  // Workspace of the brief: r ∈ [0.31, 0.52] (Table 1), θ ∈ ±0.8 rad.
  // acos loses accuracy near ±1, but r ≤ 0.52 < 3 l keeps cos q2 ≤ 0.92, so
  // the error stays near 1e-15.
  int checked = 0;
  for (int i = 0; i <= 21; ++i) {
    const double r = 0.31 + 0.01 * i;
    for (int j = 0; j <= 32; ++j) {
      const double theta = -0.8 + 0.05 * j;
      const std::optional<LegJoints> q =
          idealInverseKinematics(VirtualLeg{r, theta}, kL);
      ASSERT_TRUE(q.has_value()) << "r=" << r << " theta=" << theta;
      EXPECT_LE(q->q2, 0.0);  // flexed-knee branch
      const VirtualLeg back = idealForwardKinematics(*q, kL);
      EXPECT_NEAR(back.r, r, kTol);
      EXPECT_NEAR(back.theta, theta, kTol);
      // The general FK with the ideal q3 = q2 sees the same leg.
      const VirtualLeg measured = measuredVirtualLeg(q->q1, q->q2, q->q2, kL);
      EXPECT_NEAR(measured.r, r, kTol);
      EXPECT_NEAR(measured.theta, theta, kTol);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 22 * 33);
}

TEST(controller_four_bar, ForwardOfInverseOnFlexedBranch) {
  for (int i = 0; i <= 8; ++i) {
    const double q1 = -1.0 + 0.25 * i;
    for (int j = 0; j <= 23; ++j) {
      const double q2 = -2.5 + 0.1 * j;
      const std::optional<LegJoints> q = idealInverseKinematics(
          idealForwardKinematics(LegJoints{q1, q2}, kL), kL);
      ASSERT_TRUE(q.has_value());
      EXPECT_NEAR(q->q1, q1, kTol);
      EXPECT_NEAR(q->q2, q2, kTol);
    }
  }
}

TEST(controller_four_bar, InverseAtTheEdgesOfReach) {
  const std::optional<LegJoints> straight =
      idealInverseKinematics(VirtualLeg{maxReach(kL), 0.2}, kL);
  ASSERT_TRUE(straight.has_value());
  EXPECT_NEAR(straight->q2, 0.0, kTol);
  EXPECT_NEAR(straight->q1, -0.2, kTol);
  const std::optional<LegJoints> folded =
      idealInverseKinematics(VirtualLeg{minReach(kL), 0.0}, kL);
  ASSERT_TRUE(folded.has_value());
  EXPECT_NEAR(folded->q2, -kPi, kTol);
}

TEST(controller_four_bar, InverseRefusesUnreachableOrInvalidInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(idealInverseKinematics(VirtualLeg{3.0 * kL + 1e-9, 0.0}, kL));
  EXPECT_FALSE(idealInverseKinematics(VirtualLeg{kL - 1e-9, 0.0}, kL));
  EXPECT_FALSE(idealInverseKinematics(VirtualLeg{0.0, 0.0}, kL));
  EXPECT_FALSE(idealInverseKinematics(VirtualLeg{nan, 0.0}, kL));
  EXPECT_FALSE(idealInverseKinematics(VirtualLeg{0.4, nan}, kL));
  EXPECT_FALSE(idealInverseKinematics(VirtualLeg{0.4, 0.0}, 0.0));
  EXPECT_FALSE(idealInverseKinematics(VirtualLeg{0.4, 0.0}, -kL));
}

TEST(controller_four_bar, ReachFollowsLinkLength) {
  EXPECT_DOUBLE_EQ(minReach(0.2), 0.2);
  EXPECT_DOUBLE_EQ(maxReach(0.2), 0.6);
  // Another link length: round trip still holds.
  const std::optional<LegJoints> q =
      idealInverseKinematics(VirtualLeg{0.5, 0.1}, 0.2);
  ASSERT_TRUE(q.has_value());
  const VirtualLeg back = idealForwardKinematics(*q, 0.2);
  EXPECT_NEAR(back.r, 0.5, kTol);
  EXPECT_NEAR(back.theta, 0.1, kTol);
}

}  // namespace
}  // namespace hoptune::controller
