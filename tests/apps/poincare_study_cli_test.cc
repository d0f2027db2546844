// `hoptune poincare --study DIR` analyses a study's best set with the
// stability settings of its study.yaml (issue 21 item 3: with its defaults
// on the fast gait, poincare showed one status line for 5 minutes; copying
// six settings by hand from the study reproduced the committed radius).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "child_process.h"

namespace hoptune::apps::test {
namespace {

namespace fs = std::filesystem;

// The committed fast gait's report, reproduced to the last bit: the same
// set, model, section and regression cloud as the study's own analysis.
TEST(poincare_study_cli, TheStudysSettingsReproduceItsCommittedRadius) {
  const std::string out = tempPath("poincare_study");
  fs::remove_all(out);
  const ProcessResult r = runProcess({HOPTUNE_BINARY, "poincare", "--study",
                                      inTree("results/fast_gait"), "--threads", "2", "--out", out},
                                     600.0);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto got = nlohmann::json::parse(readFile(out + "/stability.json"));
  const auto committed =
      nlohmann::json::parse(readFile(inTree("results/fast_gait/stability/stability.json")));
  EXPECT_EQ(got["method"], "regression");
  EXPECT_EQ(got["spectral_radius"].get<double>(), committed["spectral_radius"].get<double>());
  EXPECT_EQ(got["regression"]["radius_upper"].get<double>(),
            committed["regression"]["radius_upper"].get<double>());
  EXPECT_EQ(got["threads"], 2);
  fs::remove_all(out);
}

TEST(poincare_study_cli, AFlagTheStudySetsIsRefusedAndAFolderWithoutAStudyNamed) {
  ProcessResult r = runProcess(
      {HOPTUNE_BINARY, "poincare", "--study", inTree("results/fast_gait"), "--method", "newton"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--method: is taken from the study's stability section with --study"),
            std::string::npos)
      << r.err;
  r = runProcess({HOPTUNE_BINARY, "poincare", "--study", inTree("studies")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("no study.yaml here or one level up"), std::string::npos) << r.err;
  r = runProcess({HOPTUNE_BINARY, "poincare", "--study", inTree("results/gait_library_period_one")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("give --study DIR/v_<speed>"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hoptune::apps::test
