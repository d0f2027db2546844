// GaitStability's cycle verdict and the reason it records when there is no
// radius to claim, for both methods, and the regression's amplitude ladder on
// a closed-form map (the analysis of Kenken itself is exercised by the
// poincare CLI test and by `hoptune check` on committed results).
#include "optimize/gait_stability.h"

#include <cmath>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

#include "test_maps.h"

namespace hoptune::optimize {
namespace {

// A contraction 0.7·e^{±0.5i} about 0 plus a jitter of fixed size in both
// outputs (a sawtooth of 0.04 scaled units that changes every 1e-4 of x_0,
// as a sampled controller's jumps): a small cloud sees mostly the jitter,
// a large one the contraction.
poincare::MapFactory jitteryContraction() {
  return poincare::testing::functionFactory({"a", "b"}, ::Eigen::Vector2d(1, 1), [](const ::Eigen::VectorXd& x) {
    const double r = 0.7, w = 0.5;
    ::Eigen::Matrix2d S;
    S << r * std::cos(w), -r * std::sin(w), r * std::sin(w), r * std::cos(w);
    ::Eigen::VectorXd y = S * x;
    const double u = x[0] / 1e-4 + 0.3 * x[1] / 1e-4;
    y.array() += 0.04 * (u - std::floor(u) - 0.5);
    return poincare::MapResult::success(y, 1.0);
  });
}

TEST(GaitStabilityTest, TheAmplitudeLadderKeepsTheFirstAdequateFit) {
  poincare::MapPool pool(jitteryContraction());
  GaitStabilityOptions o;
  o.method = StabilityMethod::kRegression;
  o.regression = poincare::RegressionOptions{};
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
  // Both rungs ran the same cloud size, and the count covers both.
  EXPECT_GT(g.regression.evaluations, 0);
  EXPECT_EQ(g.ladder_strides, 2 * g.regression.evaluations);

  // A first rung that is adequate ends the ladder there.
  o.amplitudes = {0.2, 0.5};
  EXPECT_EQ(analyzeOrbitByRegression(pool, ::Eigen::Vector2d(0, 0), o).amplitude_trials.size(), 1u);
  // Without a ladder: regression.amplitude alone, even if inadequate.
  o.amplitudes.clear();
  o.regression.amplitude = 0.005;
  const GaitStability one = analyzeOrbitByRegression(pool, ::Eigen::Vector2d(0, 0), o);
  ASSERT_EQ(one.amplitude_trials.size(), 1u);
  EXPECT_EQ(one.ladder_strides, one.regression.evaluations);
  EXPECT_FALSE(one.regression.fit_adequate);
  EXPECT_FALSE(one.hasCycle(1e-3));
  // A rung whose cloud leaves the basin (here: any start beyond 0.3 falls)
  // ends the ladder, and the fit of the rung before it stands.
  poincare::MapPool fragile(poincare::testing::functionFactory(
      {"a", "b"}, ::Eigen::Vector2d(1, 1),
      [jittery = std::shared_ptr<poincare::ReturnMap>(jitteryContraction()())](const ::Eigen::VectorXd& x) {
        if (x.cwiseAbs().maxCoeff() > 0.3) return poincare::MapResult::failed("fell");
        return jittery->apply(x);
      }));
  o.amplitudes = {0.005, 0.5};
  const GaitStability kept = analyzeOrbitByRegression(fragile, ::Eigen::Vector2d(0, 0), o);
  ASSERT_TRUE(kept.ok) << kept.failure;
  ASSERT_EQ(kept.amplitude_trials.size(), 2u);
  EXPECT_TRUE(std::isnan(kept.amplitude_trials[1].second));
  EXPECT_EQ(kept.regression.amplitude, 0.005);
  // A ladder must ascend.
  o.amplitudes = {0.2, 0.1};
  EXPECT_THROW(analyzeOrbitByRegression(pool, ::Eigen::Vector2d(0, 0), o), std::invalid_argument);
}

// A contraction of 0.9 (and 0.5) plus a pseudo-random jitter of up to
// ±0.06 scaled units, a deterministic hash of the start: a small cloud
// cannot tell the radius from 1, a large one can.
poincare::MapFactory noisyNearBoundary() {
  return poincare::testing::functionFactory({"a", "b"}, ::Eigen::Vector2d(1, 1), [](const ::Eigen::VectorXd& x) {
    ::Eigen::Matrix2d S;
    S << 0.9, 0.0, 0.0, 0.5;
    ::Eigen::VectorXd y = S * x;
    for (int i = 0; i < 2; ++i) {
      const double h = std::sin(x[0] * 12.9898 + x[1] * 78.233 + 37.719 * i) * 43758.5453;
      y[i] += 0.12 * (h - std::floor(h) - 0.5);
    }
    return poincare::MapResult::success(y, 1.0);
  });
}

TEST(GaitStabilityTest, AnUndecidedVerdictIsRefittedWithTheLargerCloud) {
  constexpr int kSmall = 4, kLarge = 100;
  poincare::MapPool pool(noisyNearBoundary());
  GaitStabilityOptions o;
  o.method = StabilityMethod::kRegression;
  o.regression = poincare::RegressionOptions{};
  o.regression.amplitude = 0.2;
  o.regression.pairs = kSmall;
  o.regression.lead = 1;
  o.regression.strides = 2;
  o.regression.min_explained = 0.3;
  // Without a second cloud the small one is undecided: its interval holds 1.
  const GaitStability small = analyzeOrbitByRegression(pool, ::Eigen::Vector2d(0, 0), o);
  ASSERT_TRUE(small.ok) << small.failure;
  ASSERT_TRUE(small.regression.fit_adequate);
  EXPECT_LE(small.regression.radius_lower, 1.0);
  EXPECT_GE(small.regression.radius_upper, 1.0);
  EXPECT_EQ(small.first_pairs, 0);
  // With one, the ladder runs again at kLarge pairs and decides.
  o.pairs_undecided = kLarge;
  const GaitStability big = analyzeOrbitByRegression(pool, ::Eigen::Vector2d(0, 0), o);
  ASSERT_TRUE(big.ok) << big.failure;
  EXPECT_EQ(big.first_pairs, kSmall);
  EXPECT_EQ(big.first_lower, small.regression.radius_lower);
  EXPECT_EQ(big.first_upper, small.regression.radius_upper);
  EXPECT_EQ(big.regression.pairs, kLarge);
  EXPECT_LT(big.regression.radius_upper, 1.0);
  EXPECT_NEAR(big.spectral_radius(), 0.9, 0.05);
  EXPECT_EQ(big.report.floquet.verdict, poincare::Verdict::kStable);
  // A decided first cloud is kept: the contraction of 0.7 with little jitter.
  poincare::MapPool clear(jitteryContraction());
  o.regression.pairs = 40;
  const GaitStability kept = analyzeOrbitByRegression(clear, ::Eigen::Vector2d(0, 0), o);
  ASSERT_TRUE(kept.ok) << kept.failure;
  EXPECT_LT(kept.regression.radius_upper, 1.0);
  EXPECT_EQ(kept.first_pairs, 0);
  EXPECT_EQ(kept.regression.pairs, 40);
  // The option cannot be negative.
  o.pairs_undecided = -1;
  EXPECT_THROW(analyzeOrbitByRegression(clear, ::Eigen::Vector2d(0, 0), o), std::invalid_argument);
}

TEST(GaitStabilityTest, AHorizonReportsPerStrideMultipliers) {
  // A linear map with real multipliers −0.6 and 0.3 and a pair 0.5·e^{±0.4i}
  // (block diagonal, so the multipliers are exact): fitted over 3 strides,
  // the report gives the per-stride values, the negative one real and
  // negative, not a principal complex root of −0.216.
  ::Eigen::Matrix4d S = ::Eigen::Matrix4d::Zero();
  S(0, 0) = -0.6;
  S(1, 1) = 0.3;
  S.bottomRightCorner<2, 2>() << 0.5 * std::cos(0.4), -0.5 * std::sin(0.4), 0.5 * std::sin(0.4),
      0.5 * std::cos(0.4);
  poincare::MapPool pool(poincare::testing::affineFactory(S, ::Eigen::Vector4d::Zero(), {"a", "b", "c", "d"},
                                      ::Eigen::Vector4d::Ones()));
  GaitStabilityOptions o;
  o.method = StabilityMethod::kRegression;
  o.regression = poincare::RegressionOptions{};
  o.regression.pairs = 8;
  o.regression.horizon = 3;
  const GaitStability g = analyzeOrbitByRegression(pool, ::Eigen::Vector4d(0.01, 0.02, 0.03, -0.01), o);
  ASSERT_TRUE(g.ok) << g.failure;
  EXPECT_NEAR(g.spectral_radius(), 0.6, 1e-9);
  EXPECT_NEAR(g.regression.spectral_radius, 0.6, 1e-9);
  const auto& mu = g.report.floquet.multipliers;
  ASSERT_EQ(mu.size(), 4u);
  EXPECT_NEAR(mu[0].value.real(), -0.6, 1e-9);
  EXPECT_EQ(mu[0].value.imag(), 0.0);
  EXPECT_NEAR(mu[1].modulus, 0.5, 1e-9);
  EXPECT_NEAR(std::abs(mu[1].value.imag()), 0.5 * std::sin(0.4), 1e-9);
  EXPECT_NEAR(mu[3].value.real(), 0.3, 1e-9);
  EXPECT_EQ(g.report.floquet.verdict, poincare::Verdict::kStable);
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
  g.method = StabilityMethod::kRegression;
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

// Issue 21: a report without a fixed point said "do not certify stability",
// then "verdict **unstable**", then showed a decay plot "measured
// 240889699957.8". Now it shows no verdict and no decay, and names the
// states that still move.
TEST(GaitStabilityTest, AReportWithoutAFixedPointHasNoVerdictAndNoDecay) {
  GaitStability g;
  g.ok = true;
  g.desired_speed = 1.0;
  auto& rep = g.report;
  rep.fixed_point.residual = 0.3;
  rep.fixed_point.iterations = 3;
  rep.fixed_point.x = Eigen::VectorXd::Zero(2);
  rep.fixed_point.image = (Eigen::VectorXd(2) << 0.01, 0.3).finished();
  rep.scales = Eigen::VectorXd::Ones(2);
  rep.names = {"z", "xd"};
  rep.floquet.verdict = poincare::Verdict::kUnstable;
  rep.floquet.spectral_radius = 2.5;
  rep.decay_done = true;
  rep.decay.measured = 240889699957.8;
  GaitStabilityOptions o;
  const std::string md = stabilityMarkdown(g, o, "p.yaml", "m.yaml");
  EXPECT_NE(md.find("**No period-one limit cycle.**"), std::string::npos) << md;
  EXPECT_NE(md.find("| verdict | none: no fixed point was found |"), std::string::npos) << md;
  EXPECT_EQ(md.find("**unstable**"), std::string::npos) << md;
  EXPECT_EQ(md.find("decay"), std::string::npos) << md;
  EXPECT_EQ(md.find("240889699957"), std::string::npos) << md;
  EXPECT_LT(md.find("| xd | 0 | 0.3 |"), md.find("| z | 0 | 0.01 |")) << md;  // largest first

  rep.fixed_point.residual = 1e-9;  // a fixed point: the verdict and decay are shown
  const std::string cycle = stabilityMarkdown(g, o, "p.yaml", "m.yaml");
  EXPECT_NE(cycle.find("| verdict | **unstable** |"), std::string::npos) << cycle;
  EXPECT_NE(cycle.find("![decay](decay.png)"), std::string::npos) << cycle;
}

TEST(GaitStabilityTest, AFailedAnalysisReportsItsFailure) {
  GaitStability g;
  g.failure = "the gait did not settle: fell";
  EXPECT_FALSE(g.hasCycle(1));
  EXPECT_EQ(g.noCycleReason(1), g.failure);
}

// Issue 21 item 3: an analysis stopped by Ctrl-C writes a partial report
// that says where it stopped and certifies nothing; one that ended for
// want of a cycle (stop_without_cycle) says so and shows what moves.
TEST(GaitStabilityTest, AStoppedAnalysisReportsWhatItHadAndNoVerdict) {
  GaitStability g;
  g.desired_speed = 1.0;
  g.stopped = true;
  g.stopped_phase = "Jacobian columns at eps and 10 eps";
  g.failure = "stopped on request during " + g.stopped_phase + "; this report is partial";
  auto& rep = g.report;
  rep.fixed_point.residual = 2e-8;
  rep.fixed_point.iterations = 2;
  rep.fixed_point.x = Eigen::VectorXd::Zero(2);
  rep.fixed_point.image = (Eigen::VectorXd(2) << 1e-8, 2e-8).finished();
  rep.scales = Eigen::VectorXd::Ones(2);
  rep.names = {"z", "xd"};
  GaitStabilityOptions o;
  const std::string md = stabilityMarkdown(g, o, "p.yaml", "m.yaml");
  EXPECT_NE(md.find("**Stopped on request** during Jacobian columns at eps and 10 eps"),
            std::string::npos) << md;
  EXPECT_NE(md.find("residual 2e-08 after 2 Newton iterations"), std::string::npos) << md;
  EXPECT_EQ(md.find("verdict"), std::string::npos) << md;
  EXPECT_EQ(md.find("Analysis failed"), std::string::npos) << md;
  const nlohmann::json j = stabilityJson(g, sim::ModelParams{}, "p.yaml");
  EXPECT_TRUE(j.at("stopped").get<bool>());
  EXPECT_EQ(j.at("stopped_phase").get<std::string>(), g.stopped_phase);
  EXPECT_DOUBLE_EQ(j.at("partial").at("fixed_point").at("residual").get<double>(), 2e-8);

  GaitStability skipped;
  skipped.desired_speed = 1.0;
  skipped.skipped_without_cycle = true;
  skipped.failure = "no period-one cycle: the fixed-point search ended at scaled residual 0.3";
  skipped.report = rep;
  skipped.report.fixed_point.image = (Eigen::VectorXd(2) << 0.01, 0.3).finished();
  const std::string none = stabilityMarkdown(skipped, o, "p.yaml", "m.yaml");
  EXPECT_NE(none.find("**No period-one limit cycle.**"), std::string::npos) << none;
  EXPECT_NE(none.find("stability.stop_without_cycle"), std::string::npos) << none;
  EXPECT_NE(none.find("There is no verdict"), std::string::npos) << none;
  EXPECT_NE(none.find("| xd | 0 | 0.3 |"), std::string::npos) << none;
  const nlohmann::json k = stabilityJson(skipped, sim::ModelParams{}, "p.yaml");
  EXPECT_TRUE(k.at("skipped_without_cycle").get<bool>());
  EXPECT_FALSE(k.contains("stopped"));

  // A finished report carries none of these keys.
  GaitStability plain;
  const nlohmann::json f = stabilityJson(plain, sim::ModelParams{}, "p.yaml");
  EXPECT_FALSE(f.contains("stopped"));
  EXPECT_FALSE(f.contains("skipped_without_cycle"));
  EXPECT_FALSE(f.contains("partial"));
}

}  // namespace
}  // namespace hoptune::optimize
