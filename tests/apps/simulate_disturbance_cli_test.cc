// `hoptune simulate --push/--ground-step` (issue 17, item 2): a malformed
// spec exits 2 with a message naming the flag, the field, the value and the
// valid range, before anything is written; good ones, repeated and added to
// a scenario file's own, are all recorded in summary.json with the impulse
// each push delivered. Runs of 0.12 s in free fall.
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

TEST(simulate_disturbance_cli, MalformedSpecsExit2NamingFlagFieldValueAndRange) {
  const std::string out = tempPath("bad_push");
  fs::remove_all(out);
  struct Case {
    const char* flag;
    const char* spec;
    const char* must_say;
  };
  for (const Case& c : {Case{"--push", "t=0.05,jx=abc", "--push: field 'jx' = 'abc' is not a number (valid range [-20, 20] N s)"},
                        Case{"--push", "t=0.05,jx=30", "field 'jx' = 30 is outside the valid range [-20, 20] N s"},
                        Case{"--push", "phase=landing,jx=1", "field 'phase' = 'landing' is not a phase"},
                        Case{"--push", "jx=1", "needs t=<time [s]> or phase="},
                        Case{"--ground-step", "x=1", "--ground-step: field 'dz' is missing (valid range [-0.1, 0.1] m)"}}) {
    const ProcessResult r = runProcess(
        {HOPTUNE_BINARY, "simulate", "--duration", "0.05", c.flag, c.spec, "--out", out, "--quiet"});
    EXPECT_EQ(r.exit_code, 2) << c.spec;
    EXPECT_NE(r.err.find(c.must_say), std::string::npos) << c.spec << ": " << r.err;
    EXPECT_FALSE(fs::exists(out + "/summary.json")) << c.spec;
  }
}

TEST(simulate_disturbance_cli, EveryDisturbanceIsRecordedWithItsImpulse) {
  const std::string out = tempPath("pushes");
  fs::remove_all(out);
  const std::string scenario = tempPath("pushed_scenario.yaml");
  std::ofstream(scenario) << "output: " << out << "\nduration: 0.12\n"
                          << "initial: {kind: drop, drop_height: 0.5}\n"
                          << "disturbances:\n  - push: {t: 0.02, jz: 1.0, duration: 0.005}\n";
  const ProcessResult r = runProcess({HOPTUNE_BINARY, "simulate", "--scenario", scenario,
                                      "--push", "t=0.05,jx=2", "--push", "t=0.08,jx=-1,jz=0.5",
                                      "--ground-step", "x=1,dz=0.01", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(readFile(out + "/summary.json"));
  ASSERT_TRUE(summary.contains("disturbances")) << summary.dump(2);
  const auto& d = summary["disturbances"];
  ASSERT_EQ(d.size(), 4u);  // the scenario's, then the flags' pushes, then the step
  EXPECT_EQ(d[0]["disturbance"], "push:t=0.02,jx=0,jz=1,duration=0.005");
  EXPECT_EQ(d[1]["disturbance"], "push:t=0.05,jx=2,jz=0,duration=0.01");
  EXPECT_EQ(d[2]["disturbance"], "push:t=0.08,jx=-1,jz=0.5,duration=0.01");
  EXPECT_EQ(d[3]["disturbance"], "ground_step:x=1,dz=0.01");
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(d[k]["applied"], true) << k;
    EXPECT_EQ(d[k]["trigger"], "time");
  }
  EXPECT_NEAR(d[0]["impulse_z"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(d[1]["start"].get<double>(), 0.05, 1e-12);
  EXPECT_NEAR(d[1]["impulse_x"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(d[2]["impulse_z"].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(d[3]["kind"], "ground_step");
  fs::remove_all(out);
  fs::remove(scenario);
}

}  // namespace
}  // namespace hoptune::apps::test
