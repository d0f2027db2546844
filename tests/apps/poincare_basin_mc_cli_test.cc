// `hoptune poincare --basin-starts N`: the Monte-Carlo basin with attractor
// classification on the committed 1.0 m/s gait, kept short (16 starts of up
// to 12 strides at accuracy 1e-6 after 20 settling strides, so that the
// analysed point is on the gait and starts can return to it): its section of
// stability.md/json, basin_mc.csv and .png, a replayable start per class
// that `simulate --initial` runs, `check` reproducing a recorded basin, and
// the refusal of bad flags before any work. The classifier itself is validated in
// tests/poincare/attractor_basin_test.cc.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "common/process.h"
#include "child_process.h"

namespace hoptune::apps::test {
namespace {

namespace fs = std::filesystem;

TEST(poincare_basin_mc_cli, ClassifiesStartsAndWritesReplayableRepresentatives) {
  const std::string out = tempPath("cli_basin_mc");
  const std::string params = inTree("results/period_one_1ms/best_params.yaml");
  const ProcessResult r = runProcess(
      {HOPTUNE_BINARY, "poincare", "--params", params, "--model",
       inTree("studies/models/kenken.yaml"), "--speed", "1.0", "--method", "newton", "--settle", "20",
       "--newton", "0", "--accuracy", "1e-6", "--basin-starts", "16", "--basin-seed", "5", "--basin-spread",
       "z=0.01,xd=0.1,phi=0.05,phid=0.5", "--basin-strides", "12", "--basin-period-max", "6",
       "--basin-states", "z,xd,phi,phid", "--basin-tolerance", "0.05", "--basin-recurrence",
       "0.01", "--out", out},
      600.0);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("basin (Monte Carlo), 16 starts:"), std::string::npos) << r.out;

  const nlohmann::json j = nlohmann::json::parse(readFile(out + "/stability.json"));
  ASSERT_TRUE(j.contains("basin_monte_carlo")) << j.dump().substr(0, 400);
  const nlohmann::json& b = j.at("basin_monte_carlo");
  EXPECT_EQ(b.at("starts"), 16);
  EXPECT_EQ(b.at("seed"), 5);
  EXPECT_EQ(b.at("strides"), 12);
  EXPECT_EQ(b.at("period_max"), 6);
  EXPECT_EQ(b.at("spread").at("xd"), 0.1);
  EXPECT_EQ(b.at("distance_states"), nlohmann::json({"z", "xd", "phi", "phid"}));
  ASSERT_EQ(b.at("points").size(), 16u);
  // The four outcomes partition the starts, and so do the classes.
  int outcomes = 0, classes = 0;
  for (const char* k : {"returned", "periodic", "wandering", "fell"}) {
    const nlohmann::json& p = b.at(k);
    outcomes += p.at("count").get<int>();
    EXPECT_EQ(p.at("of"), 16);
    EXPECT_LE(p.at("lower").get<double>(), p.at("fraction").get<double>());
    EXPECT_GE(p.at("upper").get<double>(), p.at("fraction").get<double>());
  }
  EXPECT_EQ(outcomes, 16);
  ASSERT_FALSE(b.at("classes").empty());
  for (const auto& c : b.at("classes")) {
    classes += c.at("share").at("count").get<int>();
    const std::string name = c.at("name");
    // Each class's representative belongs to it.
    const int rep = c.at("representative");
    EXPECT_EQ(b.at("points").at(static_cast<std::size_t>(rep)).at("class"), name);
    EXPECT_TRUE(fs::exists(out + "/basin_start_" + name + ".json")) << name;
  }
  EXPECT_EQ(classes, 16);
  for (const auto& o : b.at("orbits")) {
    EXPECT_GE(o.at("period").get<int>(), 1);
    EXPECT_LE(o.at("period").get<int>(), 6);
    EXPECT_TRUE(o.at("mean").contains("xd"));
  }

  const std::string csv = readFile(out + "/basin_mc.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 17);
  EXPECT_EQ(csv.rfind("index,z,xd,phi,phid,outcome,class,", 0), 0u) << csv.substr(0, 80);
  const std::string md = readFile(out + "/stability.md");
  EXPECT_NE(md.find("## Largest multipliers"), std::string::npos);  // the report is kept
  EXPECT_NE(md.find("## Basin of attraction (Monte Carlo)"), std::string::npos);
  EXPECT_NE(md.find("--initial basin_start_"), std::string::npos);
  if (common::programOnPath("gnuplot")) {
    EXPECT_TRUE(fs::exists(out + "/basin_mc.png"));
    EXPECT_NE(md.find("(basin_mc.png)"), std::string::npos);
  }

  // The first class's representative replays in `simulate --initial`.
  const std::string first = b.at("classes").at(0).at("name");
  const std::string run = tempPath("cli_basin_mc_replay");
  const ProcessResult s = runProcess(
      {HOPTUNE_BINARY, "simulate", "--controller", "fsm", "--params", params, "--speed", "1.0",
       "--initial", out + "/basin_start_" + first + ".json", "--duration", "0.5", "--accuracy",
       "1e-6", "--quiet", "--out", run},
      120.0);
  ASSERT_EQ(s.exit_code, 0) << s.err << s.out;
  const nlohmann::json summary = nlohmann::json::parse(readFile(run + "/summary.json"));
  EXPECT_EQ(summary.value("controller_state", std::string()),
            "restored from " + out + "/basin_start_" + first + ".json");
  fs::remove_all(run);
  fs::remove_all(out);
}

// `hoptune check` re-runs a recorded poincare command and compares its
// stability.json, the Monte-Carlo basin's key included (4 starts here).
TEST(poincare_basin_mc_cli, CheckReproducesARecordedBasin) {
  const std::string out = tempPath("cli_basin_mc_check");
  const ProcessResult r = runProcess(
      {HOPTUNE_BINARY, "poincare", "--params", inTree("results/period_one_1ms/best_params.yaml"),
       "--model", inTree("studies/models/kenken.yaml"), "--speed", "1.0", "--method", "newton",
       "--settle", "20", "--newton", "0", "--accuracy", "1e-6", "--basin-starts", "4", "--basin-strides", "12",
       "--basin-period-max", "6", "--basin-states", "z,xd,phi,phid", "--basin-tolerance", "0.05",
       "--out", out},
      600.0);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const ProcessResult c = runProcess({HOPTUNE_BINARY, "check", out}, 600.0);
  EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
  EXPECT_NE(c.out.find("basin_monte_carlo.points"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("0 failed"), std::string::npos) << c.out;
  fs::remove_all(out);
}

TEST(poincare_basin_mc_cli, BadFlagsAreRefusedBeforeAnyWork) {
  struct Case {
    std::vector<std::string> flags;
    std::string names;
  };
  for (const Case& c : {Case{{"--basin-strides", "12"}, "--basin-strides"},  // < 2 × 8
                        Case{{"--basin-spread", "z=0.01,bogus=1"}, "bogus"},
                        Case{{"--basin-spread", "z=-1"}, "--basin-spread"},
                        Case{{"--basin-spread", "z=0.01", "--basin-plot-axes", "xd,z"},
                             "--basin-plot-axes"}}) {
    const std::string out = tempPath("cli_basin_mc_bad");
    std::vector<std::string> args = {HOPTUNE_BINARY, "poincare", "--basin-starts", "4", "--out", out};
    if (c.flags.front() != "--basin-strides") args.insert(args.end(), {"--basin-strides", "16"});
    args.insert(args.end(), c.flags.begin(), c.flags.end());
    const ProcessResult r = runProcess(args);
    EXPECT_NE(r.exit_code, 0) << c.names;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.names;
  }
}

}  // namespace
}  // namespace hoptune::apps::test
