// `hoptune simulate`'s outputs appear together or not at all: an unwritable
// summary leaves no time series without it and exits non-zero with a
// labelled message; a title that is not UTF-8 still gets its summary; a
// rerun without --plot (or --animate) leaves no stale plot (or animation)
// beside its new data; a bad state file is refused before anything is
// written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "child_process.h"
#include "common/process.h"

namespace hoptune::apps::test {
namespace {

namespace fs = std::filesystem;

std::string writeScenario(const std::string& name, const std::string& title,
                          const std::string& out) {
  const std::string path = tempPath(name);
  std::ofstream f(path, std::ios::binary);
  f << "title: \"" << title << "\"\noutput: " << out << "\nduration: 0.05\n";
  return path;
}

TEST(simulate_outputs_cli, UnwritableSummaryLeavesNoHalfSet) {
  const std::string out = tempPath("half_set");
  fs::remove_all(out);
  fs::create_directories(out + "/summary.json");  // a directory where the summary is due
  const ProcessResult r = runProcess(
      {HOPTUNE_BINARY, "simulate", "--scenario", writeScenario("half.yaml", "drop", out), "--quiet"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("cannot write the run's outputs: " + out + "/summary.json"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out + "/timeseries.csv"));
  fs::remove_all(out);
}

TEST(simulate_outputs_cli, TitleThatIsNotUtf8StillGetsItsSummary) {
  const std::string out = tempPath("latin1");
  fs::remove_all(out);
  const ProcessResult r = runProcess(
      {HOPTUNE_BINARY, "simulate", "--scenario", writeScenario("latin1.yaml", "caf\xe9", out), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(readFile(out + "/summary.json"));
  EXPECT_EQ(summary["title"], "caf\xef\xbf\xbd");  // U+FFFD in place of the stray byte
  EXPECT_TRUE(fs::exists(out + "/timeseries.csv"));
  fs::remove_all(out);
}

TEST(simulate_outputs_cli, RerunWithoutPlotsRemovesStalePlots) {
  const std::string out = tempPath("stale");
  fs::remove_all(out);
  fs::create_directories(out);
  for (const char* name : {"states.png", "hydraulics.png", "stick_figures.png"})
    std::ofstream(out + "/" + name) << "old picture";
  const ProcessResult r = runProcess({HOPTUNE_BINARY, "simulate", "--duration", "0.05", "--out",
                                      out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
  for (const char* name : {"states.png", "hydraulics.png", "stick_figures.png"})
    EXPECT_FALSE(fs::exists(out + "/" + name)) << name;
  fs::remove_all(out);
}

// Issue 18, finding 1: a scenario title holding gnuplot syntax and an --out
// path holding shell syntax ran `touch` (through gnuplot's `system` and the
// shell), and a plain apostrophe in --out lost the plots with exit 0. Now
// both stay data: the plots are written and no command runs.
TEST(simulate_outputs_cli, HostileTitleAndOutPathRunNothingAndStillPlot) {
  if (!common::programOnPath("gnuplot")) GTEST_SKIP() << "gnuplot is not installed";
  const std::string root = tempPath("hostile");
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string out = root + "/o';touch " + root + "/BY_SHELL;'x";
  const std::string title = "x'; system \\\"touch " + root + "/BY_GNUPLOT\\\"; print '";
  const ProcessResult r =
      runProcess({HOPTUNE_BINARY, "simulate", "--scenario",
                  writeScenario("hostile.yaml", title, "unused"), "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out + "/states.png")) << r.err;
  EXPECT_TRUE(fs::exists(out + "/hydraulics.png")) << r.err;
  EXPECT_FALSE(fs::exists(root + "/BY_SHELL"));
  EXPECT_FALSE(fs::exists(root + "/BY_GNUPLOT"));
  const auto summary = nlohmann::json::parse(readFile(out + "/summary.json"));
  EXPECT_EQ(summary["title"], "x'; system \"touch " + root + "/BY_GNUPLOT\"; print '");
  fs::remove_all(root);
}

// --animate writes the viewer and its GIF; a rerun without it removes both,
// so no animation of an older run is left beside the new data.
TEST(simulate_outputs_cli, AnimateWritesTheViewerAndARerunWithoutItRemovesIt) {
  const std::string out = tempPath("animate");
  fs::remove_all(out);
  ProcessResult r = runProcess({HOPTUNE_BINARY, "simulate", "--duration", "0.05", "--out", out,
                                "--animate", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = readFile(out + "/animation.html");
  EXPECT_NE(html.find("hoptune-animation-1"), std::string::npos);
  // The GIF needs gnuplot; without it simulate says so and still succeeds.
  if (r.err.find("animation.gif skipped") == std::string::npos) {
    EXPECT_EQ(readFile(out + "/animation.gif").substr(0, 6), "GIF89a");
  }
  r = runProcess({HOPTUNE_BINARY, "simulate", "--duration", "0.05", "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out + "/animation.html"));
  EXPECT_FALSE(fs::exists(out + "/animation.gif"));
  fs::remove_all(out);
}

// A state file that cannot be used ends the command with exit 2 before any
// output is written (it used to "complete" as an integrator failure).
TEST(simulate_outputs_cli, BadStateFileExitsTwoWithoutOutputs) {
  const std::string out = tempPath("bad_state_out");
  fs::remove_all(out);
  const std::string state = tempPath("bad_state.json");
  std::ofstream(state) << R"({"format": "hoptune-state-1", "t": 0, "q": {"phi": 0}})";
  const ProcessResult r = runProcess({HOPTUNE_BINARY, "simulate", "--initial", state, "--duration",
                                      "0.05", "--out", out, "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(state + ": key 'q.x' is missing"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace hoptune::apps::test
