// `hoptune check` on recorded runs, end to end: `simulate`, `actuator`,
// `sweep` and `poincare` record their command line, model hash and git
// revision; `check` re-runs the recorded command into a scratch folder and
// passes when the numbers reproduce; a tampered number fails naming the
// field and both values, a wrong model hash fails, and a folder without a
// recorded command fails saying to regenerate it. Also: `simulate
// --scenario FILE --out DIR` writes into DIR, not the scenario's output.
//
// Runs are short: 0.2-0.6 s of simulated time, and two Poincaré analyses
// of a few strides at accuracy 1e-4.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "child_process.h"

namespace hoptune::apps::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json readJson(const std::string& path) { return json::parse(readFile(path)); }

void writeJson(const std::string& path, const json& j) { std::ofstream(path) << j.dump(2) << "\n"; }

// A fresh passive drop of `duration` s into `dir`, by flags.
void simulate(const std::string& dir, const std::string& duration) {
  fs::remove_all(dir);
  const ProcessResult r =
      runProcess({HOPTUNE_BINARY, "simulate", "--duration", duration, "--quiet", "--out", dir});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
}

// The folder column of check's rows: the folder and its parent.
std::string shown(const std::string& dir) {
  const fs::path p(dir);
  return p.parent_path().filename().string() + "/" + p.filename().string();
}

ProcessResult check(const std::string& dir) {
  return runProcess({HOPTUNE_BINARY, "check", dir}, 300.0);
}

TEST(check_runs_cli, ARecordedScenarioRunWritesIntoOutAndReproduces) {
  const std::string root = tempPath("check_scenario");
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string scenario = root + "/drop.yaml";
  const std::string own_output = root + "/scenario_output";
  std::ofstream(scenario) << "title: short drop\noutput: " << own_output
                          << "\nduration: 0.2\ninitial: {kind: drop, drop_height: 0.1}\n"
                             "input: {kind: zero}\n";
  const std::string dir = root + "/run";
  const ProcessResult r =
      runProcess({HOPTUNE_BINARY, "simulate", "--scenario", scenario, "--quiet", "--out", dir});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(dir + "/summary.json"));
  EXPECT_FALSE(fs::exists(own_output)) << "--out replaces the scenario's output folder";
  const json s = readJson(dir + "/summary.json");
  EXPECT_EQ(s["command"], json({HOPTUNE_BINARY, "simulate", "--scenario", scenario, "--quiet",
                                "--out", dir}));
  EXPECT_EQ(s["model_file"], "studies/models/kenken.yaml");
  ASSERT_TRUE(s["model_hash"].is_string());
  EXPECT_EQ(s["model_hash"].get<std::string>().size(), 16u);
  ASSERT_TRUE(s["git_revision"].is_string());
  EXPECT_FALSE(s["git_revision"].get<std::string>().empty());

  const ProcessResult c = check(dir);
  EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
  EXPECT_NE(c.out.find("check: 0 study folder(s), 1 recorded run(s), "), std::string::npos) << c.out;
  EXPECT_NE(c.out.find(" checks, 0 failed"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("| ok | " + shown(dir) + " | - | re-run of the recorded command | "),
            std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find("| reproduces: summary.json end_reason | \"completed\" | \"completed\" |"),
            std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find("| reproduces: summary.json integrator_steps | "), std::string::npos) << c.out;
  EXPECT_FALSE(fs::exists(own_output)) << "the re-run too writes into its --out";
  fs::remove_all(root);
}

TEST(check_runs_cli, ATamperedNumberFailsNamingTheFieldAndBothValues) {
  const std::string dir = tempPath("check_tampered");
  simulate(dir, "0.6");  // touchdown, lift-off and the apex at 0.51 s
  json s = readJson(dir + "/summary.json");
  ASSERT_EQ(s["apex_times"].size(), 1u) << s.dump(2);
  ASSERT_TRUE(check(dir).exit_code == 0);
  const long steps = s["integrator_steps"].get<long>();
  const double apex = s["apex_times"][0].get<double>();
  s["integrator_steps"] = steps + 1;
  s["apex_times"][0] = 0.75;
  writeJson(dir + "/summary.json", s);
  const ProcessResult c = check(dir);
  EXPECT_EQ(c.exit_code, 1) << c.out << c.err;
  EXPECT_NE(c.out.find("| **FAIL** | " + shown(dir) + " | - | reproduces: summary.json integrator_steps | " +
                       std::to_string(steps + 1) + " | " + std::to_string(steps) + " |"),
            std::string::npos)
      << c.out;
  char now[32];
  std::snprintf(now, sizeof now, "%.12g", apex);
  EXPECT_NE(c.out.find("| **FAIL** | " + shown(dir) + " | - | reproduces: summary.json apex_times[0] "
                       "(1 of 1 values in apex_times[] differ) | 0.75 | " +
                       std::string(now) + " |"),
            std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find(" checks, 2 failed"), std::string::npos) << c.out;
  fs::remove_all(dir);
}

TEST(check_runs_cli, AWrongModelHashFails) {
  const std::string dir = tempPath("check_hash");
  simulate(dir, "0.2");
  json s = readJson(dir + "/summary.json");
  const std::string hash = s["model_hash"];
  s["model_hash"] = "0000000000000000";
  writeJson(dir + "/summary.json", s);
  const ProcessResult c = check(dir);
  EXPECT_EQ(c.exit_code, 1) << c.out << c.err;
  EXPECT_NE(c.out.find("| **FAIL** | " + shown(dir) + " | - | model hash unchanged "
                       "(studies/models/kenken.yaml) | 0000000000000000 | " +
                       hash + " |"),
            std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find(" checks, 1 failed"), std::string::npos) << c.out;
  fs::remove_all(dir);
}

TEST(check_runs_cli, AFolderWithoutARecordedCommandFailsSayingToRegenerateIt) {
  const std::string dir = tempPath("check_nocommand");
  simulate(dir, "0.2");
  json s = readJson(dir + "/summary.json");
  s.erase("command");
  writeJson(dir + "/summary.json", s);
  const ProcessResult c = check(dir);
  EXPECT_EQ(c.exit_code, 1) << c.out << c.err;
  EXPECT_NE(c.out.find("| **FAIL** | " + shown(dir) + " | - | recorded command (summary.json "
                       "\"command\") | - | missing: summary.json does not record the command "
                       "that wrote it; regenerate this folder with that command"),
            std::string::npos)
      << c.out;
  EXPECT_EQ(c.err.find("re-running"), std::string::npos) << "nothing is re-run: " << c.err;
  fs::remove_all(dir);
}

TEST(check_runs_cli, ActuatorSweepAndPoincareRunsReproduce) {
  const std::string root = tempPath("check_kinds");
  fs::remove_all(root);
  fs::create_directories(root);
  const std::vector<std::string> regression = {
      "--settle",           "1",   "--method",           "regression", "--orbit", "2",
      "--regression-pairs", "4",   "--regression-states", "z,xd,phi",  "--regression-lead",
      "0",                  "--regression-strides",       "1",          "--accuracy", "1e-4",
      "--regression-amplitude", "0.2", "--regression-pairs-undecided", "0"};
  std::vector<std::vector<std::string>> commands = {
      {HOPTUNE_BINARY, "actuator", "--mode", "step", "--current", "0.01", "--duration", "0.2",
       "--out", root + "/actuator"},
      {HOPTUNE_BINARY, "sweep", "--speeds", "0", "0.5", "--duration", "0.2", "--no-plot", "--out",
       root + "/sweep"},
      {HOPTUNE_BINARY, "poincare", "--speed", "1.0", "--out", root + "/poincare"},
      {HOPTUNE_BINARY, "poincare", "--sweep", "1:1:1", "--out", root + "/poincare_sweep"}};
  for (int k : {2, 3}) commands[k].insert(commands[k].end(), regression.begin(), regression.end());
  for (const auto& cmd : commands) {
    const ProcessResult r = runProcess(cmd, 120.0);
    ASSERT_EQ(r.exit_code, 0) << cmd[1] << ": " << r.out << r.err;
  }
  for (const auto& [file, k] : std::vector<std::pair<std::string, int>>{
           {"/actuator/summary.json", 0},
           {"/sweep/sweep.json", 1},
           {"/poincare/stability.json", 2},
           {"/poincare_sweep/sweep.json", 3}}) {
    const json j = readJson(root + file);
    EXPECT_EQ(j["command"], json(commands[k])) << file;
    EXPECT_TRUE(j["model_hash"].is_string()) << file;
    EXPECT_TRUE(j["git_revision"].is_string()) << file;
    EXPECT_EQ(j["model_file"], "studies/models/kenken.yaml") << file;
  }
  const json sweep = readJson(root + "/sweep/sweep.json");
  ASSERT_TRUE(sweep["runs"].is_array());
  ASSERT_EQ(sweep["runs"].size(), 2u);
  EXPECT_EQ(sweep["runs"][1]["desired_speed"], 0.5);
  EXPECT_EQ(readJson(root + "/poincare_sweep/sweep.json")["runs"].size(), 1u);

  const ProcessResult c = check(root);
  EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
  EXPECT_NE(c.out.find("check: 0 study folder(s), 4 recorded run(s), "), std::string::npos) << c.out;
  EXPECT_NE(c.out.find(" checks, 0 failed"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("| ok | " + shown(root + "/sweep") + " | 0.50 | reproduces: sweep.json metrics.duration |"),
            std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find("| ok | " + shown(root + "/poincare") + " | 1.00 | reproduces: stability.json "
                       "regression.spectral_radius |"),
            std::string::npos)
      << c.out;

  // One speed of the sweep tampered with: its row has that speed.
  json s = readJson(root + "/sweep/speed_0.50/summary.json");
  const long steps = s["integrator_steps"].get<long>();
  s["integrator_steps"] = steps + 7;
  writeJson(root + "/sweep/speed_0.50/summary.json", s);
  const ProcessResult t = check(root + "/sweep");
  EXPECT_EQ(t.exit_code, 1) << t.out << t.err;
  EXPECT_NE(t.out.find("| **FAIL** | " + shown(root + "/sweep") + " | 0.50 | reproduces: "
                       "speed_0.50/summary.json integrator_steps | " +
                       std::to_string(steps + 7) + " | " + std::to_string(steps) + " |"),
            std::string::npos)
      << t.out;
  fs::remove_all(root);
}

}  // namespace
}  // namespace hoptune::apps::test
