// Validation 4: results do not depend on the number of OpenMP threads. The
// whole analysis of the Garcia walker (Jacobian columns, step-size study,
// decay trajectories) and a basin grid are computed on 1 and on 2 threads
// and compared bit for bit.
#include <omp.h>

#include <cstring>

#include <gtest/gtest.h>

#include "poincare/poincare.h"
#include "validation_models.h"

namespace hoptune::poincare::testing {
namespace {

MapFactory walker() {
  return [] { return std::make_unique<SimplestWalkerMap>(SimplestWalkerParams{0.009}); };
}

bool bitwiseEqual(const ::Eigen::MatrixXd& a, const ::Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

LimitCycleReport analyze(int threads) {
  omp_set_num_threads(threads);
  MapPool pool(walker());
  AnalysisOptions o;
  o.epsilon = 1e-4;
  return analyzeLimitCycle(pool, ::Eigen::Vector2d(0.2, -0.2), o);
}

TEST(DeterminismTest, AnalysisIsBitwiseIdenticalOnOneAndTwoThreads) {
  const LimitCycleReport one = analyze(1);
  const LimitCycleReport two = analyze(2);
  ASSERT_TRUE(one.ok) << one.failure;
  ASSERT_TRUE(two.ok) << two.failure;
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);
  EXPECT_TRUE(bitwiseEqual(one.fixed_point.x, two.fixed_point.x));
  EXPECT_TRUE(bitwiseEqual(one.jacobian.jacobian, two.jacobian.jacobian));
  EXPECT_TRUE(bitwiseEqual(one.step_study.large.jacobian, two.step_study.large.jacobian));
  ASSERT_EQ(one.floquet.multipliers.size(), two.floquet.multipliers.size());
  for (std::size_t i = 0; i < one.floquet.multipliers.size(); ++i)
    EXPECT_EQ(one.floquet.multipliers[i].value, two.floquet.multipliers[i].value);
  // Everything in the report except the thread count itself.
  nlohmann::json a = toJson(one), b = toJson(two);
  a.erase("threads");
  b.erase("threads");
  EXPECT_EQ(a.dump(), b.dump());
}

TEST(DeterminismTest, BasinIsIdenticalOnOneAndTwoThreads) {
  const LimitCycleReport r = analyze(1);
  ASSERT_TRUE(r.ok);
  BasinOptions o;
  o.axes = {{"theta", -0.02, 0.02, 3}, {"thetadot", -0.02, 0.02, 3}};
  o.max_strides = 8;
  o.tolerance = 1e-2;
  omp_set_num_threads(1);
  MapPool pool1(walker());
  const BasinTable one = estimateBasin(pool1, r.fixed_point.x, o);
  omp_set_num_threads(2);
  MapPool pool2(walker());
  const BasinTable two = estimateBasin(pool2, r.fixed_point.x, o);
  EXPECT_EQ(pool2.lastThreadCount(), 2);
  EXPECT_EQ(basinCsv(one), basinCsv(two));
  // Both outcomes occur on this grid (the basin is a thin diagonal strip).
  EXPECT_GT(one.recovered, 1);
  EXPECT_GT(one.failed, 0);
}

}  // namespace
}  // namespace hoptune::poincare::testing
