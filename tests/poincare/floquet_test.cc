// Tests of jacobian.h, floquet.h and step_size_study.h on maps whose
// Jacobian and multipliers are known exactly.
#include "poincare/floquet.h"

#include <omp.h>

#include <cmath>

#include <gtest/gtest.h>

#include "poincare/jacobian.h"
#include "poincare/step_size_study.h"
#include "test_maps.h"

namespace hoptune::poincare::testing {
namespace {

using Complex = std::complex<double>;

TEST(JacobianTest, CentralDifferencesAreExactOnAQuadraticMap) {
  const Henon henon;
  MapPool pool(henon.factory());
  const ::Eigen::Vector2d x = henon.fixedPoint();
  const JacobianResult j = finiteDifferenceJacobian(pool, x, 1e-4);
  ASSERT_TRUE(j.ok) << j.failure;
  // Central differences have no truncation error on a quadratic; what is
  // left is round-off, ~1e-16/1e-4 = 1e-12.
  EXPECT_LT((j.jacobian - henon.jacobian(x)).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_NEAR(j.period_gradient[0], 2 * x[0], 1e-11);
  EXPECT_NEAR(j.period_gradient[1], 0.0, 1e-11);
  EXPECT_EQ(j.evaluations, 4);
}

TEST(JacobianTest, ScaledJacobianUsesTheStateScales) {
  ::Eigen::Matrix2d A;
  A << 0.5, 2.0, -0.1, 0.3;
  const ::Eigen::Vector2d scales(0.01, 10.0);
  MapPool pool(affineFactory(A, ::Eigen::Vector2d(1, 2), {"a", "b"}, scales));
  const JacobianResult j = finiteDifferenceJacobian(pool, ::Eigen::Vector2d(1, 2), 1e-3);
  ASSERT_TRUE(j.ok);
  EXPECT_DOUBLE_EQ(j.steps[0], 1e-5);
  EXPECT_DOUBLE_EQ(j.steps[1], 1e-2);
  const ::Eigen::Matrix2d S = scales.cwiseInverse().asDiagonal() * A * scales.asDiagonal();
  EXPECT_LT((j.scaled - S).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(JacobianTest, FailedColumnIsReportedByName) {
  MapPool pool(functionFactory({"a", "b"}, ::Eigen::Vector2d(1, 1), [](const ::Eigen::VectorXd& x) {
    if (x[1] < 0) return MapResult::failed("fell");
    return MapResult::success(x, 1.0);
  }));
  const JacobianResult j = finiteDifferenceJacobian(pool, ::Eigen::Vector2d(1, 0), 1e-3);
  EXPECT_FALSE(j.ok);
  EXPECT_NE(j.failure.find("'b', -h side failed: fell"), std::string::npos) << j.failure;
}

TEST(FloquetTest, SortsClassifiesAndNamesEigenvectors) {
  // Upper-triangular: eigenvalues are the diagonal 0.5, −2, 0.9.
  ::Eigen::Matrix3d S;
  S << 0.5, 0.0, 0.3, 0.0, -2.0, 0.0, 0.0, 0.0, 0.9;
  const FloquetResult f =
      floquetAnalysis(S, ::Eigen::Vector3d(1, 2, 4), {"p", "q", "r"});
  ASSERT_TRUE(f.ok) << f.failure;
  ASSERT_EQ(f.multipliers.size(), 3u);
  EXPECT_NEAR(f.multipliers[0].value.real(), -2.0, 1e-14);
  EXPECT_NEAR(f.multipliers[1].value.real(), 0.9, 1e-14);
  EXPECT_NEAR(f.multipliers[2].value.real(), 0.5, 1e-14);
  EXPECT_EQ(f.multipliers[0].label, "unstable");
  EXPECT_EQ(f.multipliers[1].label, "stable");
  EXPECT_EQ(f.verdict, Verdict::kUnstable);
  EXPECT_DOUBLE_EQ(f.spectral_radius, 2.0);
  EXPECT_EQ(f.dominant, 0);
  // −2's eigenvector is e_q; named, normalized to exactly 1; in state units ×2.
  EXPECT_EQ(f.multipliers[0].largest.front().name, "q");
  EXPECT_EQ(f.multipliers[0].vector_scaled[1], Complex(1, 0));
  EXPECT_NEAR(std::abs(f.multipliers[0].vector[1] - Complex(2, 0)), 0.0, 1e-15);
  // 0.9's eigenvector: (S − 0.9 I) v = 0 → v ∝ (0.3/0.4, 0, 1) = (0.75, 0, 1).
  const Multiplier& m = f.multipliers[1];
  EXPECT_EQ(m.largest[0].name, "r");
  EXPECT_EQ(m.largest[1].name, "p");
  EXPECT_NEAR(m.vector_scaled[0].real(), 0.75, 1e-13);
  EXPECT_NEAR(std::abs(m.vector_scaled[1]), 0.0, 1e-13);
}

TEST(FloquetTest, ComplexPairListsPositiveImaginaryPartFirst) {
  const double r = 0.8, angle = 1.0;
  ::Eigen::Matrix2d S;
  S << r * std::cos(angle), -r * std::sin(angle), r * std::sin(angle), r * std::cos(angle);
  const FloquetResult f = floquetAnalysis(S, ::Eigen::Vector2d(1, 1), {"a", "b"});
  ASSERT_TRUE(f.ok);
  EXPECT_GT(f.multipliers[0].value.imag(), 0);
  EXPECT_EQ(f.multipliers[1].value, std::conj(f.multipliers[0].value));
  EXPECT_NEAR(f.spectral_radius, r, 1e-14);
  EXPECT_EQ(f.verdict, Verdict::kStable);
  EXPECT_FALSE(f.modal_inverse.size() == 0);
}

TEST(FloquetTest, ExpectedNeutralMultiplierIsExcludedFromTheVerdict) {
  ::Eigen::Matrix2d S;
  S << 1.0 + 1e-7, 0.2, 0.0, 0.6;
  FloquetOptions options;
  options.expected_neutral = 1;
  const FloquetResult f = floquetAnalysis(S, ::Eigen::Vector2d(1, 1), {"E", "u"}, options);
  ASSERT_TRUE(f.ok);
  EXPECT_EQ(f.neutral_found, 1);
  EXPECT_EQ(f.multipliers[0].label, "neutral (energy)");
  EXPECT_EQ(f.multipliers[0].kind, MultiplierKind::kNeutral);
  EXPECT_EQ(f.dominant, 1);
  EXPECT_NEAR(f.spectral_radius_excluding_neutral, 0.6, 1e-14);
  EXPECT_EQ(f.verdict, Verdict::kStable);
  EXPECT_TRUE(f.warnings.empty());

  // Not told about it, the same multiplier makes the verdict marginal.
  const FloquetResult plain = floquetAnalysis(S, ::Eigen::Vector2d(1, 1), {"E", "u"});
  EXPECT_EQ(plain.verdict, Verdict::kMarginal);
  EXPECT_EQ(plain.multipliers[0].label, "marginal");
}

TEST(FloquetTest, MissingNeutralMultiplierWarnsAndCounts) {
  ::Eigen::Matrix2d S;
  S << 1.1, 0.0, 0.0, 0.6;
  FloquetOptions options;
  options.expected_neutral = 1;
  const FloquetResult f = floquetAnalysis(S, ::Eigen::Vector2d(1, 1), {"E", "u"}, options);
  ASSERT_TRUE(f.ok);
  EXPECT_EQ(f.neutral_found, 0);
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_NE(f.warnings[0].find("expected a neutral (energy) multiplier"), std::string::npos);
  EXPECT_EQ(f.verdict, Verdict::kUnstable);
}

TEST(FloquetTest, RejectsBadInput) {
  EXPECT_FALSE(floquetAnalysis(::Eigen::MatrixXd(2, 3), ::Eigen::Vector2d(1, 1), {"a", "b"}).ok);
  ::Eigen::Matrix2d S = ::Eigen::Matrix2d::Identity();
  S(0, 1) = NAN;
  EXPECT_FALSE(floquetAnalysis(S, ::Eigen::Vector2d(1, 1), {"a", "b"}).ok);
  // A defective Jacobian (Jordan block) has no modal coordinates.
  ::Eigen::Matrix2d J;
  J << 0.5, 1.0, 0.0, 0.5;
  const FloquetResult f = floquetAnalysis(J, ::Eigen::Vector2d(1, 1), {"a", "b"});
  ASSERT_TRUE(f.ok);
  EXPECT_EQ(f.modal_inverse.size(), 0);
  EXPECT_FALSE(f.warnings.empty());
}

TEST(StepSizeStudyTest, SmoothMapAgreesAndAKinkDisagrees) {
  const Henon henon;
  MapPool smooth(henon.factory());
  const StepSizeStudy s = stepSizeStudy(smooth, henon.fixedPoint(), 1e-5, 10);
  ASSERT_TRUE(s.ok) << s.failure;
  // Quadratic map: both steps exact up to round-off (1e-16/1e-5).
  EXPECT_LT(s.matrix_disagreement, 1e-9);
  EXPECT_LT(s.multiplier_disagreement, 1e-9);

  // Slope 0.5, with a kink to slope 0.9 at 3e-5 above x* = 0: the larger
  // step straddles it, the smaller does not.
  MapPool kinked(functionFactory({"q"}, ::Eigen::VectorXd::Constant(1, 1.0), [](const ::Eigen::VectorXd& x) {
    const double d = x[0] - 3e-5;
    return MapResult::success(::Eigen::VectorXd::Constant(1, 0.5 * x[0] + (d > 0 ? 0.4 * d : 0.0)), 1.0);
  }));
  const StepSizeStudy k = stepSizeStudy(kinked, ::Eigen::VectorXd::Zero(1), 1e-5, 10);
  ASSERT_TRUE(k.ok);
  EXPECT_NEAR(k.small.jacobian(0, 0), 0.5, 1e-10);
  EXPECT_GT(k.matrix_disagreement, 0.1);
  EXPECT_GT(k.multiplier_disagreement, 0.1);
}

TEST(StepSizeStudyTest, JacobianIsBitwiseIndependentOfThreadCount) {
  const Henon henon;
  MapPool pool(henon.factory());
  omp_set_num_threads(1);
  const JacobianResult one = finiteDifferenceJacobian(pool, henon.fixedPoint(), 1e-5);
  omp_set_num_threads(2);
  const JacobianResult two = finiteDifferenceJacobian(pool, henon.fixedPoint(), 1e-5);
  EXPECT_EQ(pool.lastThreadCount(), 2);
  EXPECT_TRUE(one.jacobian == two.jacobian);
}

}  // namespace
}  // namespace hoptune::poincare::testing
