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
                                      "0.5", "--duration", "1.2", "--no-plot", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  // The same speeds with the baseline for both: the 0 m/s run (the library's
  // set there is the baseline) is the same hop for hop, the 0.5 m/s run
  // (another K_f) is not, so each speed ran its own set.
  const std::string base = tempPath("cli_library_sweep_baseline");
  const ProcessResult b = runProcess({HOPTUNE_BINARY, "sweep", "--params",
                                      inTree("studies/fsm_baseline.yaml"), "--speeds", "0", "0.5",
                                      "--duration", "1.2", "--no-plot", "--out", base});
  ASSERT_EQ(b.exit_code, 0) << b.out << b.err;
  auto hops = [](const std::string& dir) {
    return nlohmann::json::parse(readFile(dir + "/summary.json"))["per_hop"].dump();
  };
  EXPECT_EQ(hops(out + "/speed_0.00"), hops(base + "/speed_0.00"));
  EXPECT_NE(hops(out + "/speed_0.50"), hops(base + "/speed_0.50"));
  fs::remove_all(base);
  // sweep.json: the recorded command line (for `hoptune check`) and the runs.
  const nlohmann::json sweep = nlohmann::json::parse(readFile(out + "/sweep.json"));
  EXPECT_EQ(sweep["command"],
            nlohmann::json({HOPTUNE_BINARY, "sweep", "--library", lib, "--speeds", "0", "0.5",
                            "--duration", "1.2", "--no-plot", "--out", out}));
  EXPECT_TRUE(sweep["model_hash"].is_string());
  EXPECT_TRUE(sweep["git_revision"].is_string());
  const nlohmann::json& all = sweep["runs"];
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0]["params_file"], lib + "/v_0.00/best_params.yaml");
  EXPECT_EQ(all[1]["params_file"], lib + "/v_0.50/best_params.yaml");
  const nlohmann::json s = nlohmann::json::parse(readFile(out + "/speed_0.50/summary.json"));
  EXPECT_EQ(s["params_file"], lib + "/v_0.50/best_params.yaml");
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  // A library tuned on another model: the runs go ahead on --model, with a
  // warning that names both.
  std::ofstream(lib + "/study_info.json")
      << R"({"study": "lib", "git_revision": "x", "model_file": "studies/models/other.yaml",
             "model_hash": "0123456789abcdef"})";
  const ProcessResult w = runProcess({HOPTUNE_BINARY, "sweep", "--library", lib, "--speeds", "0",
                                      "--duration", "0.3", "--no-plot", "--out", out});
  EXPECT_EQ(w.exit_code, 0) << w.err;
  EXPECT_NE(w.err.find("warning: the library was tuned on studies/models/other.yaml (model hash "
                       "0123456789abcdef)"),
            std::string::npos)
      << w.err;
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
