// Tests of fixed_point.h on closed-form maps with known fixed points.
// Tolerances: 1e-10 is the default Newton residual (scaled, scales 1 here);
// on these maps S − I is well conditioned, so the error is of that order.
#include "poincare/fixed_point.h"

#include <cmath>

#include <gtest/gtest.h>

#include "test_maps.h"

namespace hoptune::poincare::testing {
namespace {

TEST(FixedPointTest, NewtonFindsTheHenonSaddle) {
  // The Hénon fixed point is a saddle (multipliers ≈ −1.92 and 0.16): plain
  // iteration runs away from it, Newton does not.
  const Henon henon;
  MapPool pool(henon.factory());
  FixedPointOptions options;
  options.max_step = 1.0;
  const FixedPointResult r = findFixedPoint(pool, ::Eigen::Vector2d(0.5, 0.2), options);
  ASSERT_TRUE(r.converged) << r.message;
  // Tolerance: the requested residual 1e-10, and (S − I) is well conditioned.
  EXPECT_NEAR(r.x[0], henon.fixedPoint()[0], 1e-10);
  EXPECT_NEAR(r.x[1], henon.fixedPoint()[1], 1e-10);
  EXPECT_LE(r.residual, options.tolerance);
  EXPECT_DOUBLE_EQ(r.period, 1 + r.x[0] * r.x[0]);
  // Quadratic convergence: a handful of iterations.
  EXPECT_LE(r.iterations, 8);
  EXPECT_EQ(static_cast<int>(r.residual_history.size()), r.iterations + 1);
}

TEST(FixedPointTest, LineSearchTamesAnOvershootingNewton) {
  // F(x) = P(x) − x = −atan(x − 1): undamped Newton from |x − 1| > 1.39
  // diverges; the Armijo backtracking converges.
  MapPool pool(functionFactory({"q"}, ::Eigen::VectorXd::Constant(1, 1.0), [](const ::Eigen::VectorXd& x) {
    return MapResult::success((x.array() - std::atan(x[0] - 1)).matrix(), 1.0);
  }));
  FixedPointOptions options;
  options.max_step = 100;  // no cap: only the line search damps
  const FixedPointResult r = findFixedPoint(pool, ::Eigen::VectorXd::Constant(1, 4.0), options);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.x[0], 1.0, 1e-10);
}

TEST(FixedPointTest, BacktracksOutOfAFailureRegion) {
  // F(x) = −atan(x − 1) again, but the map fails ("fell") for x < −0.5. From
  // x = 3 the full Newton step (−5.5) lands at −2.5, where the map fails;
  // the line search halves the step to x ≈ 0.23 and goes on from there.
  MapPool pool(functionFactory({"q"}, ::Eigen::VectorXd::Constant(1, 1.0), [](const ::Eigen::VectorXd& x) {
    if (x[0] < -0.5) return MapResult::failed("fell");
    return MapResult::success((x.array() - std::atan(x[0] - 1)).matrix(), 1.0);
  }));
  FixedPointOptions options;
  options.max_step = 100;
  const FixedPointResult r = findFixedPoint(pool, ::Eigen::VectorXd::Constant(1, 3.0), options);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.x[0], 1.0, 1e-10);
  // A guess in the failure region is a result, not an exception.
  const FixedPointResult bad = findFixedPoint(pool, ::Eigen::VectorXd::Constant(1, -1.0), options);
  EXPECT_FALSE(bad.converged);
  EXPECT_NE(bad.message.find("fell"), std::string::npos) << bad.message;
}

// A conservative-like map with a family of fixed points u = e²: e is kept
// (multiplier 1), u relaxes towards e² (multiplier 0.5).
MapFactory familyFactory() {
  return functionFactory({"e", "u"}, ::Eigen::Vector2d(1.0, 1.0), [](const ::Eigen::VectorXd& x) {
    ::Eigen::VectorXd q(2);
    q << x[0], x[0] * x[0] + 0.5 * (x[1] - x[0] * x[0]);
    return MapResult::success(q, 1.0);
  });
}

TEST(FixedPointTest, HeldStatePicksAMemberOfTheFamily) {
  MapPool pool(familyFactory());
  FixedPointOptions options;
  options.held = {"e"};
  const FixedPointResult r = findFixedPoint(pool, ::Eigen::Vector2d(0.7, 3.0), options);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.x[0], 0.7);  // held exactly
  EXPECT_NEAR(r.x[1], 0.49, 1e-10);
}

TEST(FixedPointTest, LeastSquaresHandlesTheSingularDirectionUnheld) {
  // Nothing held: S − I is singular along e; the minimum-norm step leaves e
  // alone, so Newton converges to the member with the guess's e.
  MapPool pool(familyFactory());
  const FixedPointResult r = findFixedPoint(pool, ::Eigen::Vector2d(0.7, 3.0));
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.x[1], r.x[0] * r.x[0], 1e-10);
}

TEST(FixedPointTest, PreIterationConvergesAStableOrbit) {
  // Affine contraction with multipliers 0.5 and −0.3: iteration alone reaches
  // the tolerance; Newton then has nothing to do.
  ::Eigen::Matrix2d A;
  A << 0.5, 0.0, 0.2, -0.3;
  const ::Eigen::Vector2d x_star(1.0, -2.0);
  MapPool pool(affineFactory(A, x_star, {"a", "b"}, ::Eigen::Vector2d(1.0, 1.0)));
  FixedPointOptions options;
  options.pre_iterations = 200;
  options.pre_tolerance = 1e-13;
  options.tolerance = 1e-12;
  const FixedPointResult r = findFixedPoint(pool, ::Eigen::Vector2d(3.0, 4.0), options);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_GT(r.pre_iterations, 10);
  EXPECT_LT(r.pre_iterations, 200);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_NEAR((r.x - x_star).cwiseAbs().maxCoeff(), 0.0, 1e-12);
}

TEST(FixedPointTest, UnknownHeldNameThrows) {
  MapPool pool(familyFactory());
  FixedPointOptions options;
  options.held = {"energy"};
  EXPECT_THROW(findFixedPoint(pool, ::Eigen::Vector2d(0.7, 3.0), options), std::invalid_argument);
}

}  // namespace
}  // namespace hoptune::poincare::testing
