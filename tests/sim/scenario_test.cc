// Scenario files through the strict reader: the committed scenarios load,
// and damaged ones are refused naming the file, the key and the range.
#include "sim/scenario.h"

#include <gtest/gtest.h>

#include <string>

#include "test_util.h"

namespace hoptune::sim {
namespace {

std::string errorOf(const std::string& name, const std::string& text) {
  const std::string path = test::writeTemp(name, text);
  try {
    loadScenario(path);
  } catch (const ScenarioError& e) {
    return std::string(e.what()).substr(path.size());
  }
  return "(loaded)";
}

TEST(sim_scenario, CommittedScenarioLoads) {
  const Scenario s = loadScenario(test::sourceDir() + "/studies/characteristic/stance_hip_extend.yaml");
  EXPECT_EQ(s.output, "results/characteristic/stance_hip_extend");
  EXPECT_EQ(s.run.duration, 0.25);
  EXPECT_EQ(s.run.initial.kind, InitialCondition::Kind::kStanding);
  EXPECT_EQ(s.hip.kind, ChannelSchedule::Kind::kStep);
  EXPECT_EQ(s.hip.value, 0.003);
  EXPECT_EQ(s.knee.value, 0.0);
  ASSERT_EQ(s.snapshots.size(), 6u);
  EXPECT_EQ(s.snapshots.back(), 0.25);
}

TEST(sim_scenario, DamagedScenariosAreRefusedWithFileKeyAndRange) {
  const std::string ok = "output: out\nduration: 1\n";
  EXPECT_EQ(errorOf("dup.yaml", ok + "duration: 2\n"), ": key 'duration' is given twice (again at line 3)");
  EXPECT_EQ(errorOf("range.yaml", "output: out\nduration: 7200\n"),
            ": key 'duration' = 7200 is outside the valid range [0, 3600]");
  EXPECT_EQ(errorOf("quoted.yaml", "output: out\nduration: '1'\n"),
            ": key 'duration' = '1' is not a number (valid range [0, 3600])");
  EXPECT_EQ(errorOf("hex.yaml", ok + "initial: {drop_height: 0x1}\n"),
            ": key 'initial.drop_height' = '0x1' is not a number (valid range [0, 2])");
  EXPECT_EQ(errorOf("kind.yaml", ok + "input: {kind: ramp}\n"),
            ": key 'input.kind' = 'ramp' is not one of: zero, constant, step, sine, csv");
  EXPECT_EQ(errorOf("unknown.yaml", ok + "initial: {kind: drop, speed: 1}\n").substr(0, 30),
            ": key 'initial.speed' is unkno");
  EXPECT_EQ(errorOf("missing.yaml", "duration: 1\n"), ": key 'output' is missing");
  EXPECT_EQ(errorOf("snap.yaml", ok + "snapshots: [0.1, nan]\n"),
            ": key 'snapshots[1]' = 'nan' is not a number (valid range [0, 3600])");
  EXPECT_EQ(errorOf("two.yaml", ok + "---\n" + ok).substr(0, 22), ": holds 2 YAML documen");
}

}  // namespace
}  // namespace hoptune::sim
