// GaitStability's cycle verdict and the reason it records when there is no
// radius to claim, for both methods, and the regression's amplitude ladder on
// a closed-form map (the analysis of Kenken itself is exercised by the
// poincare CLI test and by `hoptune check` on committed results).
#include "optimize/gait_stability.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_maps.h"

namespace hoptune::optimize {
namespace {

// A contraction 0.7·e^{±0.5i} about 0 plus a jitter of fixed size in both
// outputs (a sawtooth of 0.04 scaled units that changes every 1e-4 of x_0,
// as a sampled controller's jumps): a small cloud sees mostly the jitter,
// a large one the contraction.
MapFactory jitteryContraction() {
  return testing::functionFactory({"a", "b"}, ::Eigen::Vector2d(1, 1), [](const ::Eigen::VectorXd& x) {
    const double r = 0.7, w = 0.5;
    ::Eigen::Matrix2d S;
    S << r * std::cos(w), -r * std::sin(w), r * std::sin(w), r * std::cos(w);
    ::Eigen::VectorXd y = S * x;
    const double u = x[0] / 1e-4 + 0.3 * x[1] / 1e-4;
    y.array() += 0.04 * (u - std::floor(u) - 0.5);
    return MapResult::success(y, 1.0);
  });
}

TEST(GaitStabilityTest, TheAmplitudeLadderKeepsTheFirstAdequateFit) {
  MapPool pool(jitteryContraction());
  GaitStabilityOptions o;
  o.method = "regression";
  o.regression = RegressionOptions{};
  o.regression.pairs = 40;
  o.regression.lead = 1;
  o.regression.strides = 2;
  o.amplitudes = {0.005, 0.2, 0.5};
  const GaitStability g = analyzeOrbitByRegression(pool, ::Eigen::Vector2d(0, 0), o);
  ASSERT_TRUE(g.ok) << g.failure;
  // 0.005 is below the jitter (the fit explains little), 0.2 rises above it
  // and is kept; 0.5 is not tried.
  ASSERT_EQ(g.amplitude_trials.size(), 2u);
  EXPECT_EQ(g.amplitude_trials[0].first, 0.005);
  EXPECT_LT(g.amplitude_trials[0].second, 0.5);
  EXPECT_EQ(g.amplitude_trials[1].first, 0.2);
  EXPECT_GE(g.amplitude_trials[1].second, 0.5);
  EXPECT_EQ(g.regression.amplitude, 0.2);
  EXPECT_TRUE(g.regression.fit_adequate);
  EXPECT_NEAR(g.spectral_radius(), 0.7, 0.05);

  // A first rung that is adequate ends the ladder there.
  o.amplitudes = {0.2, 0.5};
  EXPECT_EQ(analyzeOrbitByRegression(pool, ::Eigen::Vector2d(0, 0), o).amplitude_trials.size(), 1u);
  // Without a ladder: regression.amplitude alone, even if inadequate.
  o.amplitudes.clear();
  o.regression.amplitude = 0.005;
  const GaitStability one = analyzeOrbitByRegression(pool, ::Eigen::Vector2d(0, 0), o);
  ASSERT_EQ(one.amplitude_trials.size(), 1u);
  EXPECT_FALSE(one.regression.fit_adequate);
  EXPECT_FALSE(one.hasCycle(1e-3));
  // A ladder must ascend.
  o.amplitudes = {0.2, 0.1};
  EXPECT_THROW(analyzeOrbitByRegression(pool, ::Eigen::Vector2d(0, 0), o), std::invalid_argument);
}

TEST(GaitStabilityTest, NewtonCycleIsDecidedByTheResidual) {
  GaitStability g;
  g.ok = true;
  g.report.fixed_point.residual = 0.25;
  EXPECT_FALSE(g.hasCycle(1e-3));
  EXPECT_EQ(g.noCycleReason(1e-3), "no period-one cycle (residual 0.25)");
  EXPECT_TRUE(g.hasCycle(0.5));
  EXPECT_EQ(g.noCycleReason(0.5), "");
}

TEST(GaitStabilityTest, RegressionReasonNamesWhichConditionFailed) {
  GaitStability g;
  g.ok = true;
  g.method = "regression";
  g.report.fixed_point.residual = 10;  // ignored by the regression's verdict
  g.regression.min_explained = 0.5;
  g.regression.fit_adequate = false;
  g.regression.fixed_point_inside = true;
  EXPECT_FALSE(g.hasCycle(1e-3));
  EXPECT_NE(g.noCycleReason(1e-3).find("explains less than 50 %"), std::string::npos)
      << g.noCycleReason(1e-3);
  g.regression.fit_adequate = true;
  g.regression.fixed_point_inside = false;
  EXPECT_NE(g.noCycleReason(1e-3).find("outside the range of its data"), std::string::npos)
      << g.noCycleReason(1e-3);
  g.regression.fixed_point_inside = true;
  EXPECT_TRUE(g.hasCycle(1e-3));
  EXPECT_EQ(g.noCycleReason(1e-3), "");
}

TEST(GaitStabilityTest, AFailedAnalysisReportsItsFailure) {
  GaitStability g;
  g.failure = "the gait did not settle: fell";
  EXPECT_FALSE(g.hasCycle(1));
  EXPECT_EQ(g.noCycleReason(1), g.failure);
}

}  // namespace
}  // namespace hoptune::optimize
