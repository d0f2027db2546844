// The accuracy contract's stability clause (issue 16, item 3): the fast
// gait's spectral radius, estimated by the same regression as its committed
// report (results/fast_gait/study.yaml, stability section) but with the
// reference integrator (Simbody's Runge–Kutta–Merson), lies inside the
// bootstrap interval the fast scheme committed. The interval is the
// report's own statement of its uncertainty, so a scheme whose error moved
// the radius by more than that would fail here.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "controller/fsm_params.h"
#include "optimize/gait_stability.h"
#include "optimize/study.h"
#include "optimize/study_runner.h"
#include "sim/model_params.h"
#include "study_test_support.h"

namespace hoptune::optimize {
namespace {

TEST(RadiusContractTest, ReferenceIntegratorRadiusLiesInTheCommittedInterval) {
  const std::string dir = testing::resolveInSource("results/fast_gait");
  const Study study = loadStudy(dir + "/study.yaml", testing::sourceResolver());
  std::ifstream in(dir + "/stability/stability.json");
  ASSERT_TRUE(in) << "no committed stability report in " << dir;
  const nlohmann::json committed = nlohmann::json::parse(in);
  ASSERT_EQ(committed.at("method"), "regression");
  const double lower = committed.at("regression").at("radius_lower").get<double>();
  const double upper = committed.at("regression").at("radius_upper").get<double>();

  sim::ModelParams model = sim::loadModelParams(testing::resolveInSource(study.model_file));
  ASSERT_EQ(model.simulation.integrator, sim::IntegratorScheme::kSampled)
      << "the committed report should come from the fast scheme";
  model.simulation.integrator = sim::IntegratorScheme::kRkm;
  const controller::FsmParams best = controller::readFsmParams(dir + "/best_params.yaml");
  const GaitStability g =
      analyzeGait(model, best, study.speeds.front(), gaitStabilityOptions(study, true));
  ASSERT_TRUE(g.failure.empty()) << g.failure;
  const double rho = g.regression.spectral_radius;
  std::printf("fast gait radius: reference %.4f, committed %.4f [%.4f, %.4f]\n", rho,
              committed.at("spectral_radius").get<double>(), lower, upper);
  EXPECT_GE(rho, lower);
  EXPECT_LE(rho, upper);
}

}  // namespace
}  // namespace hoptune::optimize
