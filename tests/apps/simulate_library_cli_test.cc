// `hoptune simulate --library DIR --speed-profile ...`: a bad profile or a
// flag that does not fit is refused (exit 2) before anything is written,
// naming the flag, the entry, the value and the valid range; a good one
// writes the per-hop table, the segment errors and the figure of desired
// against measured speed, and prints the summary line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "child_process.h"

namespace hoptune::apps::test {
namespace {

namespace fs = std::filesystem;

const std::string kLibrary = "results/gait_library_period_one";

ProcessResult simulate(const std::vector<std::string>& extra, const std::string& out) {
  std::vector<std::string> args = {HOPTUNE_BINARY, "simulate", "--quiet", "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  return runProcess(args);
}

TEST(simulate_library_cli, RefusesBadProfilesAndFlagsBeforeWritingAnything) {
  const std::string out = tempPath("cli_transition_refused");
  fs::remove_all(out);
  const std::string lib = inTree(kLibrary);
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  const Case cases[] = {
      {{"--library", lib, "--speed-profile", "0:0,4:3.0"},
       "--speed-profile: entry 2 '4:3.0': speed 3 m/s is outside the valid range [0, 2.5] m/s"},
      {{"--library", lib, "--speed-profile", "1:0,4:1"},
       "--speed-profile: entry 1 '1:0': the first time is 1 s; it must be 0"},
      {{"--library", lib, "--speed-profile", "0:0,4:1,2:1.5"},
       "--speed-profile: entry 3 '2:1.5': time 2 s does not increase (the previous is 4 s)"},
      {{"--library", lib, "--speed-profile", "0:0;4:1"}, "--speed-profile: entry 1 '0:0;4:1'"},
      {{"--library", lib}, "--library: needs --speed-profile"},
      {{"--speed-profile", "0:0"}, "--speed-profile: needs --library DIR"},
      {{"--library", lib, "--speed-profile", "0:0", "--speed", "1"},
       "--speed: is replaced by --library's sets"},
      {{"--library", lib, "--speed-profile", "0:0", "--params", "studies/fsm_baseline.yaml"},
       "--params: is replaced by --library's sets"},
      {{"--blend", "nearest"}, "--blend: needs --library DIR and --speed-profile"},
      {{"--library", lib, "--speed-profile", "0:0", "--blend", "cubic"}, "--blend"},
      {{"--library", inTree("studies"), "--speed-profile", "0:0"},
       "no v_<speed>/best_params.yaml"},
  };
  for (const Case& c : cases) {
    const ProcessResult r = simulate(c.args, out);
    EXPECT_EQ(r.exit_code, 2) << c.expected << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "nothing may be written: " << c.expected;
  }
}

TEST(simulate_library_cli, WritesTheHopTableFigureAndSummaryLine) {
  const std::string out = tempPath("cli_transition");
  fs::remove_all(out);
  const ProcessResult r = simulate({"--library", inTree(kLibrary), "--speed-profile",
                                    "0:0.5,1:0.5,3:1.0", "--profile-shape", "ramp",
                                    "--blend", "nearest", "--duration", "3"},
                                   out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("--library given: running the FSM controller"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << "same model: no hash warning\n" << r.err;
  EXPECT_NE(r.out.find("simulate: transition: no fall in 3 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tracking RMS per segment: 0-1 s "), std::string::npos) << r.out;
  const std::string csv = readFile(out + "/transition.csv");
  EXPECT_EQ(csv.rfind("hop,touchdown_s,next_touchdown_s,desired_speed_mps,", 0), 0u) << csv;
  const nlohmann::json summary = nlohmann::json::parse(readFile(out + "/summary.json"));
  const int hops = summary["transition"]["hops"].get<int>();
  EXPECT_GE(hops, 4);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), hops + 1) << csv;
  EXPECT_EQ(summary["blend"], "nearest");
  EXPECT_EQ(summary["speed_profile"], "0:0.5,1:0.5,3:1");
  // Two segments: the last breakpoint is at the end of the run.
  EXPECT_EQ(summary["transition"]["segments"].size(), 2u);
  EXPECT_NE(readFile(out + "/transition.md").find("| segment | time (s) |"), std::string::npos);
  for (const char* f : {"transition.png", "transition.svg"})
    EXPECT_GT(fs::file_size(out + "/" + f), 1000u) << f;
  fs::remove_all(out);
}

}  // namespace
}  // namespace hoptune::apps::test
