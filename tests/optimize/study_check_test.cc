// Tests of study_check.h (`hoptune check`): a freshly written results
// folder whose acceptance criteria hold passes; a folder whose recorded
// acceptance_run.mean_speed was tampered with, whose best_params.yaml was
// edited, or whose study.yaml asks for a criterion the set does not meet
// fails, each with a row that names the check, the recorded and the
// recomputed value; unreadable or incomplete folders fail with a row too;
// and findStudyResults finds results folders without descending into them.
//
// Simulated time per test process: one 1.2 s candidate and two 1.5 s
// acceptance runs to write the folder, then 1.5 s per check.
#include "optimize/study_check.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "controller/fsm_params.h"
#include "optimize/study.h"
#include "optimize/study_runner.h"
#include "sim/model_params.h"
#include "study_test_support.h"

namespace hoptune::optimize {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::readFile;
using testing::ScratchDir;
using testing::sourceResolver;
using testing::writeFile;

// One evaluation (Nelder–Mead starts at the start set), so the best set is
// the baseline, which hops without falling at 1 m/s (for 20 s; 1.5 s here).
// The one criterion besides "no fall" is loose on purpose: |mean speed −
// 1 m/s| ≤ 1 m/s holds for any gait that moves forward at all (the baseline
// makes about 0.8 m/s over its first hops), so the row is real but does not
// hang on the tuning of the start set.
const char kCheckStudy[] =
    "name: check-probe\n"
    "parameters:\n"
    "  k_f: {lower: 0.03, upper: 0.12}\n"
    "scenario: {duration: 1.2, window: 2}\n"
    "algorithm: {name: neldermead, max_evaluations: 1}\n"
    "acceptance: {duration: 1.5, speed_error_max: 1}\n";

CheckReport checkResults(const std::string& dir) {
  CheckOptions o;
  o.stability = false;  // no spectral radius is recorded (report_stability = false)
  o.progress = false;
  o.resolve = sourceResolver();
  return checkStudyResults(dir, o);
}

class StudyCheckTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = std::make_unique<ScratchDir>("study-check");
    results_ = *scratch_ / "results/check-probe";
    const Study study = parseStudy(kCheckStudy, "check.yaml", sourceResolver());
    StudyRunOptions o;
    o.out = results_;
    o.progress = false;
    o.report_stability = false;  // the check runs with stability = false too
    o.resolve = sourceResolver();
    runStudy(study, o);  // compare = true: summary.json records acceptance_run
  }
  static void TearDownTestSuite() { scratch_.reset(); }

  static CheckReport check(const std::string& dir) { return checkResults(dir); }
  /// A copy of the fresh results folder to tamper with.
  static std::string copyOfResults(const std::string& name) {
    const std::string dir = *scratch_ / ("results/" + name);
    fs::copy(results_, dir, fs::copy_options::recursive);
    return dir;
  }
  static const CheckRow* row(const CheckReport& r, const std::string& criterion) {
    for (const CheckRow& x : r.rows)
      if (x.criterion == criterion) return &x;
    return nullptr;
  }
  static std::vector<std::string> failing(const CheckReport& r) {
    std::vector<std::string> f;
    for (const CheckRow& x : r.rows)
      if (!x.pass) f.push_back(x.criterion + " (recorded " + x.recorded + ", now " + x.now + ")");
    return f;
  }
  static std::string fmt6(double v) {  // the check's number format
    char b[48];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
  }

  static std::unique_ptr<ScratchDir> scratch_;
  static std::string results_;
};

std::unique_ptr<ScratchDir> StudyCheckTest::scratch_;
std::string StudyCheckTest::results_;

TEST_F(StudyCheckTest, PassesOnFreshResults) {
  const CheckReport r = check(results_);
  EXPECT_TRUE(r.pass()) << r.table();
  EXPECT_EQ(r.failures(), 0);
  // The rows that must be there: the model, the parameter file, the
  // criteria of the study and the recorded numbers.
  for (const char* c : {"model hash unchanged (studies/models/kenken.yaml)",
                        "best_params.yaml = recorded best", "no fall in 1.5 s",
                        "speed error (mean of the last 2 hops) <= 1 m/s", "reproduces: mean_speed", "reproduces: speed_rms",
                        "reproduces: hops"}) {
    const CheckRow* x = row(r, c);
    ASSERT_NE(x, nullptr) << "no row '" << c << "' in\n" << r.table();
    EXPECT_TRUE(x->pass) << c;
    EXPECT_EQ(x->study, "check-probe");
  }
  EXPECT_EQ(row(r, "no fall in 1.5 s")->now, "no fall");
  EXPECT_EQ(row(r, "best_params.yaml = recorded best")->now, "identical");
  EXPECT_EQ(row(r, "reproduces: mean_speed")->speed, "1.00");
  EXPECT_EQ(r.table().find("**FAIL**"), std::string::npos) << r.table();
}

TEST_F(StudyCheckTest, FailsWithAReadableRowOnTamperedEditedOrUnmetResults) {
  {
    SCOPED_TRACE("summary.json: acceptance_run.mean_speed tampered");
    const std::string dir = copyOfResults("tampered-summary");
    json s = json::parse(readFile(dir + "/summary.json"));
    const double recorded = s["acceptance_run"]["mean_speed"].get<double>();
    // 0.01 m/s is 10^4 times the reproduction tolerance (1e-6 + 1e-6·|v|).
    s["acceptance_run"]["mean_speed"] = recorded + 0.01;
    writeFile(dir + "/summary.json", s.dump(2) + "\n");
    const CheckReport r = check(dir);
    EXPECT_FALSE(r.pass());
    ASSERT_EQ(failing(r), std::vector<std::string>{"reproduces: mean_speed (recorded " +
                                                   fmt6(recorded + 0.01) + ", now " +
                                                   fmt6(recorded) + ")"})
        << r.table();
    // The table leads with the failure, marked FAIL, with both numbers.
    const std::string t = r.table();
    const std::string line = "| **FAIL** | check-probe | 1.00 | reproduces: mean_speed | " +
                             fmt6(recorded + 0.01) + " | " + fmt6(recorded) + " |\n";
    EXPECT_EQ(t.find(line), t.find('\n', t.find('\n') + 1) + 1) << t;
  }
  {
    SCOPED_TRACE("best_params.yaml edited");
    const std::string dir = copyOfResults("edited-params");
    controller::FsmParams p = controller::readFsmParams(dir + "/best_params.yaml");
    p.k_f += 0.01;  // still valid, still inside the study's bounds
    controller::writeFsmParams(p, dir + "/best_params.yaml");
    const CheckReport r = check(dir);
    EXPECT_FALSE(r.pass());
    const CheckRow* x = row(r, "best_params.yaml = recorded best");
    ASSERT_NE(x, nullptr) << r.table();
    EXPECT_FALSE(x->pass);
    EXPECT_EQ(x->now, "differs: k_f");
    EXPECT_NE(r.table().find("| **FAIL** | check-probe | 1.00 | best_params.yaml = recorded best"),
              std::string::npos)
        << r.table();
  }
  {
    SCOPED_TRACE("study.yaml: acceptance.speed_error_max = 1e-9");
    const std::string dir = copyOfResults("unmet-criterion");
    std::string y = readFile(dir + "/study.yaml");
    const std::string from = "  speed_error_max: 1\n";
    ASSERT_NE(y.find(from), std::string::npos) << y;
    y.replace(y.find(from), from.size(), "  speed_error_max: 1e-9\n");
    writeFile(dir + "/study.yaml", y);
    const CheckReport r = check(dir);
    const CheckRow* x = row(r, "speed error (mean of the last 2 hops) <= 1e-09 m/s");
    ASSERT_NE(x, nullptr) << r.table();
    EXPECT_FALSE(x->pass);
    EXPECT_GT(std::stod(x->now), 1e-9);
    EXPECT_EQ(r.failures(), 1) << r.table();  // everything else still holds
  }
}

// acceptance.push_recovery (issue 17): one row per speed and push. A push
// the gait cannot take (20 N·s, 1.5 m/s on top of its 1 m/s, at 0.3 s) fails
// its row with the reason; a small one (0.2 N·s, 0.015 m/s) passes, each
// hop after it within the loose 1 m/s of this probe (as speed_error_max).
TEST_F(StudyCheckTest, PushRecoveryRowsFailForALargePushAndPassForASmallOne) {
  const std::string dir = copyOfResults("push-recovery");
  std::string y = readFile(dir + "/study.yaml");
  const std::string from = "acceptance:\n";
  ASSERT_NE(y.find(from), std::string::npos) << y;
  const std::string recovery = ", recovery_hops: 0, speed_tolerance: 1, judged_hops: 1}\n";
  y.replace(y.find(from), from.size(),
            from + "  push_recovery:\n    - {t: 0.3, jx: 0.2" + recovery +
                "    - {t: 0.3, jx: 20, duration: 0.02" + recovery);
  writeFile(dir + "/study.yaml", y);
  const CheckReport r = check(dir);
  const std::string tail = "; every hop within 1 m/s of ẋ_d from 0 hops after it";
  const CheckRow* small = row(r, "survives push:t=0.3,jx=0.2,jz=0,duration=0.01" + tail);
  const CheckRow* large = row(r, "survives push:t=0.3,jx=20,jz=0,duration=0.02" + tail);
  ASSERT_NE(small, nullptr) << r.table();
  ASSERT_NE(large, nullptr) << r.table();
  EXPECT_TRUE(small->pass) << small->now;
  EXPECT_EQ(small->speed, "1.00");
  EXPECT_NE(small->now.find("push at 0.3 s; worst "), std::string::npos) << small->now;
  EXPECT_NE(small->now.find("; unpushed run: worst "), std::string::npos) << small->now;
  EXPECT_FALSE(large->pass) << large->now;
  EXPECT_NE(large->now.find("push at 0.3 s; "), std::string::npos) << large->now;
  EXPECT_EQ(r.failures(), 1) << r.table();  // everything else still holds
}

// Regression test (fixed in src/optimize/study_check.cc): the "best_params.yaml =
// recorded best" row once compared only the tuned keys, skipped a key
// missing from summary.json, and threw on a recorded value that is not a
// number. An edit of an untuned key that the short acceptance run does not
// feel (fall_flight_max 1 → 0.9 s; every flight here is shorter) passed
// unnoticed. The check now compares every field of the file with the
// recorded best_params, and the tuned values with best.values.
TEST_F(StudyCheckTest, EveryEditOfTheRecordedBestSetFails) {
  {
    SCOPED_TRACE("untuned key edited");
    const std::string dir = copyOfResults("edited-untuned");
    controller::FsmParams p = controller::readFsmParams(dir + "/best_params.yaml");
    p.fall_flight_max = 0.9;
    controller::writeFsmParams(p, dir + "/best_params.yaml");
    EXPECT_FALSE(check(dir).pass());
  }
  {
    SCOPED_TRACE("recorded value missing");
    const std::string dir = copyOfResults("missing-value");
    json s = json::parse(readFile(dir + "/summary.json"));
    s["best"]["values"].erase("k_f");
    writeFile(dir + "/summary.json", s.dump(2) + "\n");
    EXPECT_FALSE(check(dir).pass());
  }
  {
    SCOPED_TRACE("recorded value not a number");
    const std::string dir = copyOfResults("string-value");
    json s = json::parse(readFile(dir + "/summary.json"));
    s["best"]["values"]["k_f"] = "abc";
    writeFile(dir + "/summary.json", s.dump(2) + "\n");
    CheckReport r;
    ASSERT_NO_THROW(r = check(dir));
    EXPECT_FALSE(r.pass());
  }
}

// Issue 21 item 4: `check` printed "pass" on a study whose best set broke
// its pitch constraint. The row is a warning: the result reproduces, and
// the acceptance criteria judge the gait; the table shows it after the
// failures, marked "warn".
TEST_F(StudyCheckTest, AnInfeasibleBestSetIsAWarningRow) {
  EXPECT_EQ(row(check(results_), "search's best set meets the study's constraints"), nullptr);
  const std::string dir = copyOfResults("infeasible");
  json s = json::parse(readFile(dir + "/summary.json"));
  s["best"]["feasible"] = false;
  s["best"]["violations"] = {{"pitch_max", 1.2}};
  writeFile(dir + "/summary.json", s.dump(2) + "\n");
  const CheckReport r = check(dir);
  EXPECT_TRUE(r.pass()) << r.table();
  EXPECT_EQ(r.warnings(), 1) << r.table();
  const CheckRow* x = row(r, "search's best set meets the study's constraints");
  ASSERT_NE(x, nullptr) << r.table();
  EXPECT_TRUE(x->warning);
  EXPECT_NE(x->now.find("pitch_max exceeded by 0.12 rad"), std::string::npos) << x->now;
  const std::string t = r.table();
  const size_t warn = t.find("| warn | check-probe | 1.00 | search's best set");
  ASSERT_NE(warn, std::string::npos) << t;
  EXPECT_LT(warn, t.find("| ok |")) << t;
}

// No simulation: folders written by hand.
// `--speed`: only the asked speeds are checked, and a speed the study does
// not have fails with a row that lists the ones it has, before anything is
// simulated.
TEST_F(StudyCheckTest, ASpeedFilterChecksThatSpeedAndRefusesOneTheStudyLacks) {
  CheckOptions o;
  o.stability = false;
  o.progress = false;
  o.resolve = sourceResolver();
  o.speeds = {1.0};
  const CheckReport same = checkStudyResults(results_, o);
  EXPECT_TRUE(same.pass()) << same.table();
  EXPECT_EQ(same.rows.size(), check(results_).rows.size()) << same.table();

  o.speeds = {0.7};
  const CheckReport other = checkStudyResults(results_, o);
  EXPECT_FALSE(other.pass());
  const CheckRow* x = row(other, "speed is one of the study's");
  ASSERT_NE(x, nullptr) << other.table();
  EXPECT_FALSE(x->pass);
  EXPECT_EQ(x->speed, "0.7");
  EXPECT_EQ(x->recorded, "[1]");
  EXPECT_EQ(x->now, "not in the study");
  EXPECT_EQ(row(other, "reproduces: mean_speed"), nullptr) << other.table();
  EXPECT_EQ(other.failures(), 1) << other.table();
}

TEST(StudyCheckFolderTest, UnreadableFoldersFailWithARowAndResultsAreFound) {
  ScratchDir scratch("study-check-folders");
  const CheckReport missing = checkResults(scratch / "results/no-such-results");
  ASSERT_EQ(missing.rows.size(), 1u);
  EXPECT_FALSE(missing.pass());
  EXPECT_EQ(missing.rows[0].criterion, "results folder readable");
  EXPECT_NE(missing.rows[0].now.find("study.yaml"), std::string::npos) << missing.rows[0].now;

  // A folder with the study files but no summary.json or best_params.yaml
  // (a run killed before its end): the best set is reported unreadable.
  const Study study = parseStudy(kCheckStudy, "check.yaml", sourceResolver());
  const std::string partial = scratch / "results/partial";
  fs::create_directories(partial);
  writeFile(partial + "/study.yaml", toYaml(study));
  const json info = {{"model_hash", sim::modelHash(sim::loadModelParams(
                                        testing::resolveInSource(study.model_file)))}};
  writeFile(partial + "/study_info.json", info.dump(2));
  const CheckReport b = checkResults(partial);
  EXPECT_FALSE(b.pass());
  EXPECT_EQ(b.failures(), 1) << b.table();
  const CheckRow* model = nullptr;
  const CheckRow* best = nullptr;
  for (const CheckRow& x : b.rows) {
    if (x.criterion.rfind("model hash unchanged", 0) == 0) model = &x;
    if (x.criterion == "best set readable and runnable") best = &x;
  }
  ASSERT_NE(model, nullptr) << b.table();
  EXPECT_TRUE(model->pass);
  ASSERT_NE(best, nullptr) << b.table();
  EXPECT_FALSE(best->pass);
  EXPECT_NE(best->now.find("summary.json"), std::string::npos) << best->now;

  // findStudyResults: every folder holding a study.yaml, sorted, without
  // descending into one (a nested study.yaml is not a second result).
  const std::string other = scratch / "results/a-first";
  fs::create_directories(other + "/nested");
  writeFile(other + "/study.yaml", toYaml(study));
  writeFile(other + "/nested/study.yaml", toYaml(study));
  EXPECT_EQ(findStudyResults(scratch / "results"), (std::vector<std::string>{other, partial}));
  EXPECT_TRUE(findStudyResults(scratch / "nothing-here").empty());
}

// Regression test (fixed in src/optimize/study_check.cc findStudyResults): `hoptune
// check DIR` promises "results folders or roots to search", but a results
// folder itself is not found (only folders below the root are looked at),
// so `hoptune check results/<name>` exits 2 with "no study results". Enable
// once findStudyResults returns the root itself when it holds a study.yaml.
TEST(StudyCheckFolderTest, AResultsFolderIsItsOwnRoot) {
  ScratchDir scratch("study-check-root");
  const Study study = parseStudy(kCheckStudy, "check.yaml", sourceResolver());
  const std::string dir = scratch / "check-probe";
  fs::create_directories(dir);
  writeFile(dir + "/study.yaml", toYaml(study));
  EXPECT_EQ(findStudyResults(dir), std::vector<std::string>{dir});
}

// `--shard K/N`: item i of the (folder, speed) list goes to shard i mod N,
// so the shards are disjoint, cover every item, and keep the order; a folder
// whose study.yaml cannot be read is one item (its check reports why).
TEST(StudyCheckFolderTest, ShardsAreDisjointAndTogetherHoldEveryItem) {
  ScratchDir scratch("study-check-shards");
  const std::string lib = scratch / "results/a-library";
  const std::string one = scratch / "results/b-one";
  const std::string bad = scratch / "results/c-unreadable";
  for (const auto& d : {lib, one, bad}) fs::create_directories(d);
  const std::string library_study =
      "name: check-library\n"
      "parameters:\n"
      "  k_f: {lower: 0.03, upper: 0.12}\n"
      "scenario: {speeds: [0.5, 1.0, 1.5], duration: 1.2, window: 2}\n"
      "algorithm: {name: neldermead, max_evaluations: 1}\n";
  writeFile(lib + "/study.yaml", toYaml(parseStudy(library_study, "lib.yaml", sourceResolver())));
  writeFile(one + "/study.yaml", toYaml(parseStudy(kCheckStudy, "one.yaml", sourceResolver())));
  writeFile(bad + "/study.yaml", "name: [unclosed\n");
  const std::vector<std::string> dirs = findStudyResults(scratch / "results");
  ASSERT_EQ(dirs, (std::vector<std::string>{lib, one, bad}));
  EXPECT_EQ(studyResultSpeeds(lib, sourceResolver()), (std::vector<double>{0.5, 1.0, 1.5}));

  auto names = [](const std::vector<CheckItem>& items) {
    std::vector<std::string> out;
    for (const auto& it : items)
      out.push_back(fs::path(it.dir).filename().string() + "@" +
                    (std::isnan(it.speed) ? std::string("all") : std::to_string(it.speed).substr(0, 3)));
    return out;
  };
  EXPECT_EQ(names(checkShard(dirs, 0, 1, sourceResolver())),
            (std::vector<std::string>{"a-library@0.5", "a-library@1.0", "a-library@1.5",
                                      "b-one@1.0", "c-unreadable@all"}));
  EXPECT_EQ(names(checkShard(dirs, 0, 2, sourceResolver())),
            (std::vector<std::string>{"a-library@0.5", "a-library@1.5", "c-unreadable@all"}));
  EXPECT_EQ(names(checkShard(dirs, 1, 2, sourceResolver())),
            (std::vector<std::string>{"a-library@1.0", "b-one@1.0"}));
  // More shards than items: the last ones are empty, none is lost.
  size_t total = 0;
  for (int k = 0; k < 7; ++k) total += checkShard(dirs, k, 7, sourceResolver()).size();
  EXPECT_EQ(total, 5u);
  EXPECT_THROW(checkShard(dirs, 2, 2, sourceResolver()), std::invalid_argument);
  EXPECT_THROW(checkShard(dirs, 0, 0, sourceResolver()), std::invalid_argument);
}

}  // namespace
}  // namespace hoptune::optimize
