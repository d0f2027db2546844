// `hoptune poincare --method regression` on the repeating 1.0 m/s gait: the
// reduced stride map's report, its invariants, and the refusal of a bad
// state name or of a second cloud that is not larger. A small cloud keeps
// it to about 40 strides.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "child_process.h"

namespace hoptune::apps::test {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(poincare_regression_cli, ReducedMapReportOfARepeatingGait) {
  const std::string out = tempPath("cli_regression");
  const ProcessResult r = runProcess(
      {HOPTUNE_BINARY, "poincare", "--params", inTree("studies/tuning/starts/period_one_1ms.yaml"),
       "--model", inTree("studies/models/kenken.yaml"), "--speed", "1.0", "--settle", "6",
       "--orbit", "2", "--method", "regression", "--regression-pairs", "6",
       "--regression-strides", "1", "--accuracy", "1e-9", "--regression-amplitude", "0.2",
       "--regression-pairs-undecided", "0", "--out", out},
      600.0);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(out + "/stability.json"));
  ASSERT_TRUE(j.at("ok").get<bool>()) << j.at("failure");
  EXPECT_EQ(j.at("method"), "regression");
  const nlohmann::json& g = j.at("regression");
  EXPECT_EQ(g.at("states"), nlohmann::json({"z", "xd", "phi", "phid"}));
  // 12 starts, each one lead stride and one fitted pair.
  EXPECT_EQ(g.at("strides").get<int>(), 24);
  EXPECT_EQ(g.at("rows").get<int>(), 12);
  EXPECT_EQ(g.at("orbit_strides").get<int>(), 2);
  // The multipliers are the reduced block's: one per fitted state, and the
  // radius is the largest modulus.
  const nlohmann::json& mult = j.at("multipliers");
  ASSERT_EQ(mult.size(), 4u);
  const double rho = g.at("spectral_radius").get<double>();
  EXPECT_GT(rho, 0.0);
  EXPECT_NEAR(j.at("spectral_radius").get<double>(), rho, 1e-12);
  EXPECT_LE(g.at("radius_lower").get<double>(), g.at("radius_upper").get<double>());
  // Least squares with an intercept explains a fraction in [0, 1] of each
  // state's variance, and leaves a finite residual.
  for (const char* s : {"z", "xd", "phi", "phid"}) {
    EXPECT_TRUE(std::isfinite(g.at("residual_rms").at(s).get<double>())) << s;
    EXPECT_GE(g.at("explained").at(s).get<double>(), 0.0) << s;
    EXPECT_LE(g.at("explained").at(s).get<double>(), 1.0) << s;
  }
  const std::string md = slurp(out + "/stability.md");
  EXPECT_NE(md.find("reduced map"), std::string::npos);
  EXPECT_NE(md.find("bootstrap interval"), std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/fixed_point_state.json"));
  EXPECT_TRUE(fs::exists(out + "/multipliers.png"));
  fs::remove_all(out);
}

TEST(poincare_regression_cli, UnknownRegressionStateIsRefusedBeforeAnyWork) {
  const std::string out = tempPath("cli_regression_bad");
  const ProcessResult r = runProcess({HOPTUNE_BINARY, "poincare", "--method", "regression",
                                      "--regression-states", "z,bogus", "--out", out});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--regression-states"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bogus"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(poincare_regression_cli, ASecondCloudNoLargerThanTheFirstIsRefusedBeforeAnyWork) {
  const std::string out = tempPath("cli_regression_pairs");
  const ProcessResult r =
      runProcess({HOPTUNE_BINARY, "poincare", "--method", "regression", "--regression-pairs", "12",
                  "--regression-pairs-undecided", "8", "--out", out});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--regression-pairs-undecided = 8"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--regression-pairs = 12"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace hoptune::apps::test
