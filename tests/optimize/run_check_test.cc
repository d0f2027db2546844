// Tests of run_check.h (`hoptune check` on recorded runs), the parts that
// need no simulation: the comparison of a recorded JSON file with a re-run's
// (tolerance, rows per field and per group, a failing row naming the field
// and both values), the re-run's command line (--out redirected), which
// folders are found, and the refusals: a record without a command (with
// the message to regenerate it) or with a command that is not one of the
// recorded commands; the re-run's rows with a stub script in place of the
// hoptune binary. The re-runs of hoptune itself are tested end to end in
// tests/apps/check_runs_cli_test.cc.
#include "optimize/run_check.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "study_test_support.h"

namespace hoptune::optimize {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::ScratchDir;
using testing::sourceResolver;
using testing::writeFile;

json record() {
  return json::parse(R"({
    "command": ["hoptune", "simulate", "--duration", "0.2"],
    "git_revision": "abc",
    "model_hash": "0123",
    "wall_time": 1.5,
    "realtime_factor": 0.2,
    "end_reason": "completed",
    "duration": 0.2,
    "integrator_steps": 812,
    "metrics": {"mean_speed": 0.5, "hops": 3, "fell": false},
    "per_hop": [{"apex": 0.11, "period": 0.5}, {"apex": 0.61, "period": 0.48}],
    "apex_times": [0.11, 0.61]
  })");
}

CheckReport compare(const json& rec, const json& now) {
  CheckReport rep;
  compareRecorded(rec, now, "run", "summary.json", "-", 1e-9, rep);
  return rep;
}

const CheckRow* row(const CheckReport& rep, const std::string& criterion) {
  for (const auto& r : rep.rows)
    if (r.criterion == criterion) return &r;
  return nullptr;
}

std::string failures(const CheckReport& rep) {
  std::string s;
  for (const auto& r : rep.rows)
    if (!r.pass) s += r.criterion + ": " + r.recorded + " -> " + r.now + "\n";
  return s;
}

TEST(RunCheckCompareTest, AnIdenticalRunPassesWithOneRowPerFieldOrGroup) {
  const CheckReport rep = compare(record(), record());
  EXPECT_TRUE(rep.pass()) << failures(rep);
  ASSERT_NE(row(rep, "reproduces: summary.json metrics.mean_speed"), nullptr) << rep.table();
  EXPECT_EQ(row(rep, "reproduces: summary.json metrics.mean_speed")->recorded, "0.5");
  EXPECT_EQ(row(rep, "reproduces: summary.json end_reason")->now, "\"completed\"");
  ASSERT_NE(row(rep, "reproduces: summary.json per_hop[].apex (2 values)"), nullptr) << rep.table();
  EXPECT_EQ(row(rep, "reproduces: summary.json per_hop[].apex (2 values)")->now, "identical");
  EXPECT_NE(row(rep, "reproduces: summary.json apex_times[] (2 values)"), nullptr) << rep.table();
  // Timing, the command and the revision are not compared (the model hash
  // has its own row in checkRecordedRun).
  for (const auto& r : rep.rows) {
    EXPECT_EQ(r.criterion.find("wall_time"), std::string::npos) << r.criterion;
    EXPECT_EQ(r.criterion.find("command"), std::string::npos) << r.criterion;
    EXPECT_EQ(r.criterion.find("git_revision"), std::string::npos) << r.criterion;
    EXPECT_EQ(r.criterion.find("model_hash"), std::string::npos) << r.criterion;
  }
  json now = record();
  now["wall_time"] = 99.0;
  now["git_revision"] = "other";
  now["new_field"] = 1;  // not recorded, so not compared
  EXPECT_TRUE(compare(record(), now).pass());
}

TEST(RunCheckCompareTest, TheToleranceIsRelativeOneInABillion) {
  json now = record();
  now["metrics"]["mean_speed"] = 0.5 * (1 + 5e-10);
  EXPECT_TRUE(compare(record(), now).pass());
  now["metrics"]["mean_speed"] = 0.5 * (1 + 2e-9);
  const CheckReport rep = compare(record(), now);
  EXPECT_EQ(rep.failures(), 1) << failures(rep);
  const CheckRow* r = row(rep, "reproduces: summary.json metrics.mean_speed");
  ASSERT_NE(r, nullptr) << rep.table();
  EXPECT_FALSE(r->pass);
  EXPECT_EQ(r->recorded, "0.5");
  EXPECT_EQ(r->now, "0.500000001");
}

TEST(RunCheckCompareTest, AFailingRowNamesTheFieldAndBothValues) {
  json now = record();
  now["per_hop"][1]["apex"] = 0.625;
  now["end_reason"] = "fell";
  now["integrator_steps"] = 813;
  const CheckReport rep = compare(record(), now);
  EXPECT_EQ(rep.failures(), 3) << failures(rep);
  const CheckRow* apex =
      row(rep, "reproduces: summary.json per_hop[1].apex (1 of 2 values in per_hop[].apex differ)");
  ASSERT_NE(apex, nullptr) << rep.table();
  EXPECT_EQ(apex->recorded, "0.61");
  EXPECT_EQ(apex->now, "0.625");
  const CheckRow* end = row(rep, "reproduces: summary.json end_reason");
  ASSERT_NE(end, nullptr);
  EXPECT_FALSE(end->pass);
  EXPECT_EQ(end->recorded, "\"completed\"");
  EXPECT_EQ(end->now, "\"fell\"");
  EXPECT_FALSE(row(rep, "reproduces: summary.json integrator_steps")->pass);
  // The table puts failures first.
  EXPECT_EQ(rep.table().find("| **FAIL** | run | - | reproduces: summary.json end_reason"),
            rep.table().find("| **FAIL**"))
      << rep.table();
}

TEST(RunCheckCompareTest, AMissingFieldOrAnotherNumberOfHopsFails) {
  json now = record();
  now["metrics"].erase("hops");
  now["per_hop"].push_back({{"apex", 1.1}, {"period", 0.5}});
  const CheckReport rep = compare(record(), now);
  const CheckRow* hops = row(rep, "reproduces: summary.json metrics.hops");
  ASSERT_NE(hops, nullptr) << rep.table();
  EXPECT_FALSE(hops->pass);
  EXPECT_EQ(hops->recorded, "3");
  EXPECT_EQ(hops->now, "missing");
  const CheckRow* length = row(rep, "reproduces: summary.json per_hop length");
  ASSERT_NE(length, nullptr) << rep.table();
  EXPECT_FALSE(length->pass);
  EXPECT_EQ(length->recorded, "2");
  EXPECT_EQ(length->now, "3");
  // The hops both runs have still reproduce.
  EXPECT_TRUE(row(rep, "reproduces: summary.json per_hop[].apex (2 values)")->pass);
}

TEST(RunCheckCommandTest, TheReRunWritesOnlyIntoTheScratchFolder) {
  using V = std::vector<std::string>;
  EXPECT_EQ(rerunCommand({"./build/apps/hoptune", "simulate", "--out", "results/x", "--plot"},
                         "/bin/hoptune", "/tmp/s/out"),
            (V{"/bin/hoptune", "simulate", "--out", "/tmp/s/out", "--plot"}));
  EXPECT_EQ(rerunCommand({"hoptune", "sweep", "--out=results/section5"}, "/bin/hoptune", "/tmp/s/out"),
            (V{"/bin/hoptune", "sweep", "--out=/tmp/s/out"}));
  EXPECT_EQ(rerunCommand({"hoptune", "simulate", "--scenario", "a.yaml"}, "/bin/hoptune", "/tmp/s/out"),
            (V{"/bin/hoptune", "simulate", "--scenario", "a.yaml", "--out", "/tmp/s/out"}));
  EXPECT_EQ(rerunCommand({"hoptune", "simulate", "--sensor-log", "log.csv", "--out", "o"},
                         "/bin/hoptune", "/tmp/s/out"),
            (V{"/bin/hoptune", "simulate", "--sensor-log", "/tmp/s/sensor_log.csv", "--out",
               "/tmp/s/out"}));
}

// results/ as committed: studies are not descended into; a sweep's speed_*
// folders belong to it, while a sweep inside a sweep folder is its own.
TEST(RunCheckFolderTest, StudiesSimulateActuatorSweepAndPoincareFoldersAreFound) {
  ScratchDir scratch("run-check-find");
  const std::string r = scratch / "results";
  for (const char* d : {"study/v_1.00", "study/stability", "characteristic/drop", "actuator/step",
                        "section5/speed_0.00", "section5/speed_0.50", "section5/library/speed_0.00",
                        "poincare/one", "poincare/sweep", "empty/nothing"})
    fs::create_directories(r + "/" + d);
  for (const char* f : {"study/study.yaml", "study/summary.json", "study/v_1.00/summary.json",
                        "study/stability/stability.json", "characteristic/drop/summary.json",
                        "actuator/step/summary.json", "section5/sweep.json",
                        "section5/speed_0.00/summary.json", "section5/speed_0.50/summary.json",
                        "section5/library/sweep.json", "section5/library/speed_0.00/summary.json",
                        "poincare/one/stability.json", "poincare/sweep/sweep.json"})
    writeFile(r + "/" + f, "{}");
  EXPECT_EQ(findCheckFolders(r),
            (std::vector<std::string>{r + "/actuator/step", r + "/characteristic/drop",
                                      r + "/poincare/one", r + "/poincare/sweep", r + "/section5",
                                      r + "/section5/library", r + "/study"}));
  EXPECT_EQ(findCheckFolders(r + "/section5"),
            (std::vector<std::string>{r + "/section5", r + "/section5/library"}));
  EXPECT_EQ(findCheckFolders(r + "/characteristic/drop"),
            std::vector<std::string>{r + "/characteristic/drop"});
  EXPECT_TRUE(findCheckFolders(r + "/empty").empty());
  EXPECT_EQ(recordFileOf(r + "/section5"), "sweep.json");
  EXPECT_EQ(recordFileOf(r + "/poincare/one"), "stability.json");
  EXPECT_EQ(recordFileOf(r + "/study"), "");
}

CheckOptions options() {
  CheckOptions o;
  o.progress = false;
  o.resolve = sourceResolver();
  o.hoptune_binary = "/nonexistent/hoptune";  // never started by these tests
  return o;
}

TEST(RunCheckFolderTest, AFolderWithoutARecordedCommandFailsSayingToRegenerateIt) {
  ScratchDir scratch("run-check-nocommand");
  const std::string dir = scratch / "passive_drop";
  fs::create_directories(dir);
  writeFile(dir + "/summary.json",
            R"({"scenario": "studies/characteristic/passive_drop.yaml", "model_hash": "0123",
                "model_file": "studies/models/kenken.yaml", "duration": 0.75})");
  const CheckReport rep = checkRecordedRun(dir, options());
  EXPECT_FALSE(rep.pass());
  const CheckRow* r = row(rep, "recorded command (summary.json \"command\")");
  ASSERT_NE(r, nullptr) << rep.table();
  EXPECT_FALSE(r->pass);
  EXPECT_NE(r->now.find("does not record the command that wrote it; regenerate this folder"),
            std::string::npos)
      << r->now;
  EXPECT_NE(r->now.find("hoptune simulate --scenario studies/characteristic/passive_drop.yaml --out " +
                        dir),
            std::string::npos)
      << r->now;
  // The stale model hash is its own row.
  const CheckRow* hash = row(rep, "model hash unchanged (studies/models/kenken.yaml)");
  ASSERT_NE(hash, nullptr) << rep.table();
  EXPECT_FALSE(hash->pass);
  EXPECT_EQ(hash->recorded, "0123");

  // A sweep.json of the old form (an array of runs) says the same.
  const std::string sweep = scratch / "section5";
  fs::create_directories(sweep);
  writeFile(sweep + "/sweep.json",
            R"([{"desired_speed": 0.0, "params_file": "studies/fsm_baseline.yaml", "metrics": {}},
                {"desired_speed": 0.5, "params_file": "studies/fsm_baseline.yaml", "metrics": {}}])");
  const CheckReport s = checkRecordedRun(sweep, options());
  const CheckRow* sr = row(s, "recorded command (sweep.json \"command\")");
  ASSERT_NE(sr, nullptr) << s.table();
  EXPECT_FALSE(sr->pass);
  EXPECT_NE(sr->now.find("hoptune sweep --params studies/fsm_baseline.yaml --speeds 0 0.5"),
            std::string::npos)
      << sr->now;
  EXPECT_EQ(checkResultsFolder(sweep, options()).failures(), s.failures());
}

TEST(RunCheckFolderTest, OnlyTheRecordedCommandsAreReRun) {
  ScratchDir scratch("run-check-badcommand");
  const std::string dir = scratch / "run";
  fs::create_directories(dir);
  for (const char* command : {R"(["hoptune", "check", "results"])", R"(["hoptune"])",
                              R"("hoptune simulate")", R"(["hoptune", 3])"}) {
    SCOPED_TRACE(command);
    writeFile(dir + "/summary.json", std::string(R"({"command": )") + command + "}");
    const CheckReport rep = checkRecordedRun(dir, options());
    const CheckRow* r = row(rep, "recorded command is hoptune simulate, actuator, sweep or poincare");
    ASSERT_NE(r, nullptr) << rep.table();
    EXPECT_FALSE(r->pass);
    EXPECT_EQ(row(rep, "re-run of the recorded command"), nullptr) << rep.table();
  }
}

TEST(RunCheckFolderTest, ABinaryThatCannotStartIsAFailingRow) {
  ScratchDir scratch("run-check-nobinary");
  const std::string dir = scratch / "run";
  fs::create_directories(dir);
  writeFile(dir + "/summary.json", R"({"command": ["hoptune", "simulate", "--duration", "0.1"]})");
  const CheckReport rep = checkRecordedRun(dir, options());
  const CheckRow* r = row(rep, "re-run of the recorded command");
  ASSERT_NE(r, nullptr) << rep.table();
  EXPECT_FALSE(r->pass);
  EXPECT_EQ(r->recorded, "hoptune simulate --duration 0.1");
  EXPECT_EQ(r->now, "cannot start /nonexistent/hoptune");
}

// A stand-in for the hoptune binary: a script that writes `record` as
// summary.json into the folder its --out names, then runs `then` (shell
// text of this test, not of any record).
std::string stubBinary(const ScratchDir& scratch, const std::string& record,
                       const std::string& then = "") {
  const std::string path = scratch / "hoptune-stub";
  writeFile(path,
            "#!/bin/sh\n"
            "while [ $# -gt 0 ]; do [ \"$1\" = --out ] && out=$2; shift; done\n"
            "mkdir -p \"$out\" && printf '%s' '" + record + "' > \"$out/summary.json\"\n" + then +
                "\n");
  fs::permissions(path, fs::perms::owner_all);
  return path;
}

TEST(RunCheckFolderTest, TheReRunsFilesAreComparedWithTheRecordedOnes) {
  ScratchDir scratch("run-check-stub");
  const std::string dir = scratch / "run";
  fs::create_directories(dir);
  const std::string recorded =
      R"({"command": ["hoptune", "simulate", "--out", "run"], "metrics": {"mean_speed": 0.5}})";
  writeFile(dir + "/summary.json", recorded);
  CheckOptions o = options();
  o.hoptune_binary = stubBinary(scratch, recorded);
  const CheckReport same = checkRecordedRun(dir, o);
  const CheckRow* ran = row(same, "re-run of the recorded command");
  ASSERT_NE(ran, nullptr) << same.table();
  EXPECT_TRUE(ran->pass) << ran->now;
  EXPECT_EQ(ran->now, "exit 0");
  const CheckRow* speed = row(same, "reproduces: summary.json metrics.mean_speed");
  ASSERT_NE(speed, nullptr) << same.table();
  EXPECT_TRUE(speed->pass);

  // Another number fails its row; an exit status of 1 still compares.
  o.hoptune_binary = stubBinary(
      scratch, R"({"command": ["hoptune", "simulate", "--out", "run"], "metrics": {"mean_speed": 0.6}})",
      "exit 1");
  const CheckReport other = checkRecordedRun(dir, o);
  const CheckRow* ran_1 = row(other, "re-run of the recorded command");
  ASSERT_NE(ran_1, nullptr) << other.table();
  EXPECT_TRUE(ran_1->pass);
  EXPECT_EQ(ran_1->now, "exit 1");
  const CheckRow* differs = row(other, "reproduces: summary.json metrics.mean_speed");
  ASSERT_NE(differs, nullptr) << other.table();
  EXPECT_FALSE(differs->pass);
}

TEST(RunCheckFolderTest, AReRunEndedByASignalSaysWhichWithItsLastError) {
  ScratchDir scratch("run-check-signal");
  const std::string dir = scratch / "run";
  fs::create_directories(dir);
  writeFile(dir + "/summary.json", R"({"command": ["hoptune", "simulate", "--out", "run"]})");
  CheckOptions o = options();
  o.hoptune_binary = stubBinary(scratch, "{}", "echo 'stopping' >&2; kill -TERM $$");
  const CheckReport rep = checkRecordedRun(dir, o);
  const CheckRow* r = row(rep, "re-run of the recorded command");
  ASSERT_NE(r, nullptr) << rep.table();
  EXPECT_FALSE(r->pass);
  EXPECT_EQ(r->now, "exit 143: stopping");  // 128 + SIGTERM, as a shell reports it
}

}  // namespace
}  // namespace hoptune::optimize
