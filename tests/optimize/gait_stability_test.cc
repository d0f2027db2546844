// GaitStability's cycle verdict and the reason it records when there is no
// radius to claim, for both methods (the analysis itself is exercised by
// the poincare CLI test and by `hoptune check` on committed results).
#include "optimize/gait_stability.h"

#include <gtest/gtest.h>

namespace hoptune::optimize {
namespace {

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
