// `hoptune sweep --library`: each speed runs its own tuned set from a gait
// library's results folder, and a speed the library lacks is refused before
// anything runs, naming the speeds it has.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "child_process.h"

namespace hoptune::apps::test {
namespace {

namespace fs = std::filesystem;

// A two-speed library: the baseline at 0 m/s, and at 0.5 m/s the baseline
// with another K_f (so that the two runs' parameter files differ).
std::string makeLibrary(const std::string& name) {
  const std::string dir = tempPath(name);
  fs::remove_all(dir);
  fs::create_directories(dir + "/v_0.00");
  fs::create_directories(dir + "/v_0.50");
  fs::copy_file(inTree("studies/fsm_baseline.yaml"), dir + "/v_0.00/best_params.yaml");
  std::string text = readFile(inTree("studies/fsm_baseline.yaml"));
  const std::size_t at = text.find("k_f: ");
  EXPECT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "k_f: 0.05");
  std::ofstream(dir + "/v_0.50/best_params.yaml") << text;
  return dir;
}

TEST(sweep_library_cli, EachSpeedRunsTheLibrarysSetForIt) {
  const std::string lib = makeLibrary("cli_library");
  const std::string out = tempPath("cli_library_sweep");
  const ProcessResult r = runProcess({HOPTUNE_BINARY, "sweep", "--library", lib, "--speeds", "0",
                                      "0.5", "--duration", "0.6", "--no-plot", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json all = nlohmann::json::parse(readFile(out + "/sweep.json"));
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0]["params_file"], lib + "/v_0.00/best_params.yaml");
  EXPECT_EQ(all[1]["params_file"], lib + "/v_0.50/best_params.yaml");
  const nlohmann::json s = nlohmann::json::parse(readFile(out + "/speed_0.50/summary.json"));
  EXPECT_EQ(s["params_file"], lib + "/v_0.50/best_params.yaml");
  fs::remove_all(lib);
  fs::remove_all(out);
}

TEST(sweep_library_cli, ASpeedTheLibraryLacksIsRefusedBeforeAnythingRuns) {
  const std::string lib = makeLibrary("cli_library_gap");
  const std::string out = tempPath("cli_library_gap_sweep");
  fs::remove_all(out);
  ProcessResult r = runProcess({HOPTUNE_BINARY, "sweep", "--library", lib, "--speeds", "0", "1.0",
                                "--duration", "0.6", "--no-plot", "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no tuned set for --speeds 1.00 m/s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("v_1.00/best_params.yaml is missing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("its speeds: v_0.00, v_0.50"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written";
  // --library and --params exclude each other.
  r = runProcess({HOPTUNE_BINARY, "sweep", "--library", lib, "--params",
                  inTree("studies/fsm_baseline.yaml"), "--out", out});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("excludes"), std::string::npos) << r.err;
  fs::remove_all(lib);
}

}  // namespace
}  // namespace hoptune::apps::test
