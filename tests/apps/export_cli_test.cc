// `hoptune export` as a command: a study or parameter file becomes a
// hardware file that hoptune-controller loads; a refused export exits
// non-zero and writes nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "child_process.h"

namespace hoptune::apps::test {
namespace {

namespace fs = std::filesystem;

TEST(export_cli, ExportedFileLoadsInTheController) {
  const std::string out = tempPath("cli_hw.yaml");
  ProcessResult r =
      runProcess({HOPTUNE_BINARY, "export", "--params", inTree("studies/fsm_baseline.yaml"),
                  "--speed", "0.5", "--git-revision", "cli-test", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("export: wrote " + out), std::string::npos) << r.out;
  const std::string text = readFile(out);
  EXPECT_NE(text.find("git_revision: \"cli-test\""), std::string::npos);
  EXPECT_NE(text.find("  xdot_d: {value: 0.5, unit: \"m/s\"}"), std::string::npos);
  r = runProcess({HOPTUNE_CONTROLLER_BINARY, "--params", out, "--limits",
                  inTree("config/kenken_robot_limits.yaml"), "--check"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("xdot_d 0.5 m/s"), std::string::npos) << r.out;
  std::remove(out.c_str());
}

// config/kenken_robot_limits.yaml is what `hoptune export --robot-limits`
// writes from studies/models/kenken.yaml; after the model's limits change,
// regenerate it with
//   hoptune export --robot-limits config/kenken_robot_limits.yaml
TEST(export_cli, TheCommittedRobotLimitsFileIsWhatExportWritesFromTheModel) {
  const std::string out = tempPath("cli_robot_limits.yaml");
  ProcessResult r = runProcess({HOPTUNE_BINARY, "export", "--robot-limits", out, "--model",
                                "studies/models/kenken.yaml"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("export: wrote " + out), std::string::npos) << r.out;
  EXPECT_EQ(readFile(out), readFile(inTree("config/kenken_robot_limits.yaml")));
  // The default model is Kenken's.
  r = runProcess({HOPTUNE_BINARY, "export", "--robot-limits", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(readFile(out), readFile(inTree("config/kenken_robot_limits.yaml")));
  // It is a limits file, not a parameter export.
  r = runProcess({HOPTUNE_BINARY, "export", "--robot-limits", out, "--params",
                  inTree("studies/fsm_baseline.yaml")});
  EXPECT_NE(r.exit_code, 0);
  std::remove(out.c_str());
}

TEST(export_cli, StudyFolderExports) {
  const std::string dir = tempPath("cli_study");
  fs::create_directories(dir);
  fs::copy_file(inTree("studies/fsm_baseline.yaml"), dir + "/best_params.yaml");
  // Without study_info.json the model must be named.
  const std::string out = tempPath("cli_study_hw.yaml");
  ProcessResult r = runProcess({HOPTUNE_BINARY, "export", "--study", dir, "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--model"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = runProcess({HOPTUNE_BINARY, "export", "--study", dir, "--model",
                  inTree("studies/models/kenken.yaml"), "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(readFile(out).find("source_study: \"hoptune_apps_test_"), std::string::npos);
  fs::remove_all(dir);
  std::remove(out.c_str());
}

// Issue 21: `export --study results/fast_gait --speed 1.0` silently exported
// the 2.25 m/s tuning for 1.0 m/s. A study's set now exports at its own
// speed; another needs --retarget, and a library's folder for that speed is
// named when there is one.
TEST(export_cli, AStudysSetIsNotExportedForAnotherSpeedUnasked) {
  const std::string out = tempPath("cli_retarget.yaml");
  ProcessResult r = runProcess({HOPTUNE_BINARY, "export", "--study", inTree("results/fast_gait"),
                                "--speed", "1.0", "--out", out});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("best_params.yaml: key 'xdot_d': this set was tuned for 2.25 m/s, not "
                       "--speed 1 m/s"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));

  r = runProcess({HOPTUNE_BINARY, "export", "--study",
                  inTree("results/gait_library_period_one/v_0.50"), "--speed", "1.0", "--out",
                  out});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("export the library's set for it, " +
                       inTree("results/gait_library_period_one/v_1.00")),
            std::string::npos)
      << r.err;

  // Its own speed, or an explicit retarget, exports.
  r = runProcess({HOPTUNE_BINARY, "export", "--study", inTree("results/fast_gait"), "--speed",
                  "2.25", "--out", out});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = runProcess({HOPTUNE_BINARY, "export", "--study", inTree("results/fast_gait"), "--speed",
                  "1.0", "--retarget", "--out", out});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(readFile(out).find("xdot_d: {value: 1, unit: \"m/s\"}"), std::string::npos)
      << readFile(out);
  std::remove(out.c_str());
}

TEST(export_cli, RefusedExportExitsNonZeroAndWritesNothing) {
  const std::string params = tempPath("cli_unsafe.yaml");
  std::string text = readFile(inTree("studies/fsm_baseline.yaml"));
  const std::size_t at = text.find("k_1: 0.05");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 9, "k_1: 0.95");
  std::ofstream(params) << text;
  const std::string out = tempPath("cli_refused.yaml");
  ProcessResult r = runProcess({HOPTUNE_BINARY, "export", "--params", params, "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("field 'k_1': value 0.95 is outside the hardware range [0, 0.5] A/rad"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
  // An existing file is left as it was.
  std::ofstream(out) << "earlier export\n";
  r = runProcess({HOPTUNE_BINARY, "export", "--params", params, "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(readFile(out), "earlier export\n");
  std::remove(out.c_str());
  std::remove(params.c_str());
}

}  // namespace
}  // namespace hoptune::apps::test
