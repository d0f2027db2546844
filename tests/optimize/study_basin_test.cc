// Tests of a study's Monte-Carlo basin (study.h BasinSpec, gait_basin.h,
// the report phase and `hoptune check`) and of acceptance.beat_start:
// - the `basin` section and the new acceptance keys are read strictly,
//   round-trip through toYaml, and stay out of the checkpoint's hash;
// - beatStartRows on hand-made runs gives the analytic measures, and only a
//   strictly better set that did not fall beats its start;
// - a real one-evaluation study with a basin of 4 starts writes the basin
//   beside its stability report and in summary.json; `hoptune check` re-runs
//   the first 2 starts and passes; a record whose outcome was changed, or
//   whose returned share is below acceptance.basin_returned_min, fails with
//   its row.
//
// Simulated time: about 60 strides for the gait's analysis and 64 for the
// basin when the folder is written, then about 90 strides for the check.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "optimize/gait_basin.h"
#include "optimize/study.h"
#include "optimize/study_acceptance.h"
#include "optimize/study_check.h"
#include "optimize/study_checkpoint.h"
#include "optimize/study_runner.h"
#include "study_test_support.h"

namespace hoptune::optimize {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::errorOf;
using testing::readFile;
using testing::ScratchDir;
using testing::sourceResolver;
using testing::writeFile;

const char kBase[] =
    "name: basin-probe\n"
    "parameters:\n"
    "  k_f: {lower: 0.03, upper: 0.2}\n"
    "  theta_b: {lower: 0.1, upper: 0.35}\n";

Study parse(const std::string& extra) {
  return parseStudy(std::string(kBase) + extra, "basin.yaml", sourceResolver());
}

TEST(StudyBasinSpecTest, IsOffByDefaultAndThenNotWritten) {
  const Study s = parse("");
  EXPECT_EQ(s.basin.starts, 0);
  EXPECT_EQ(toYaml(s).find("\nbasin:"), std::string::npos);
  EXPECT_TRUE(s.acceptance.beat_start.empty());
}

TEST(StudyBasinSpecTest, IsReadAndRoundTrips) {
  const Study s = parse(
      "basin: {starts: 40, seed: 7, spread: {xd: 0.2, z: 0.005}, strides: 20, period_max: 6,\n"
      "        return_tolerance: 0.02, recurrence: 0.004, plot_axes: [z, xd], check_starts: 8,\n"
      "        states: [z, xd, phi], envelope_margin: 2}\n"
      "acceptance: {beat_start: [hop_variation, speed_rms], basin_returned_min: 0.9,\n"
      "             basin_check_returned_min: 0.75}\n");
  EXPECT_EQ(s.basin.starts, 40);
  EXPECT_EQ(s.basin.seed, 7u);
  ASSERT_EQ(s.basin.spread.size(), 2u);
  EXPECT_EQ(s.basin.spread[0].state, "xd");  // the file's order
  EXPECT_EQ(s.basin.spread[0].half_width, 0.2);
  EXPECT_EQ(s.basin.spread[1].state, "z");
  EXPECT_EQ(s.basin.strides, 20);
  EXPECT_EQ(s.basin.period_max, 6);
  EXPECT_EQ(s.basin.return_tolerance, 0.02);
  EXPECT_EQ(s.basin.recurrence, 0.004);
  EXPECT_EQ(s.basin.plot_axes, (std::vector<std::string>{"z", "xd"}));
  EXPECT_EQ(s.basin.check_starts, 8);
  EXPECT_EQ(s.basin.envelope_margin, 2);
  EXPECT_EQ(s.acceptance.beat_start, (std::vector<std::string>{"hop_variation", "speed_rms"}));
  EXPECT_EQ(s.acceptance.basin_returned_min, 0.9);
  EXPECT_EQ(s.acceptance.basin_check_returned_min, 0.75);
  const std::string y = toYaml(s);
  const Study back = parseStudy(y, "resolved.yaml", sourceResolver());
  EXPECT_EQ(toYaml(back), y);
  EXPECT_EQ(back.basin.spread[1].half_width, 0.005);
  const poincare::AttractorBasinOptions o = back.basin.options(5);
  EXPECT_EQ(o.starts, 5);
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.strides, 20);
  EXPECT_EQ(o.return_tolerance, 0.02);
  EXPECT_EQ(o.recurrence_tolerance, 0.004);
  EXPECT_EQ(o.distance_states, (std::vector<std::string>{"z", "xd", "phi"}));
  EXPECT_EQ(parse("basin: {starts: 3}\n").basin.options(3).distance_states,
            kenkenBasinDistanceStates());
}

TEST(StudyBasinSpecTest, StaysOutOfTheCheckpointHash) {
  // The basin runs in the report phase only: a finished search can be given
  // one with --report-only.
  const Study without = parse("");
  const Study with = parse("basin: {starts: 12}\nacceptance: {basin_returned_min: 0.9}\n");
  EXPECT_EQ(checkpointHash(without), checkpointHash(with));
  // ... while a searched setting still changes it (the test can fail).
  EXPECT_NE(checkpointHash(without), checkpointHash(parse("scenario: {duration: 7}\n")));
}

TEST(StudyBasinSpecTest, BadEntriesAreRefusedWithTheKeyAndValue) {
  struct Bad {
    const char* text;
    std::vector<std::string> expected;
  };
  const std::vector<Bad> bad = {
      {"basin: {starts: -1}\n", {"basin.starts", "-1"}},
      {"basin: {starts: 4, spread: {xdot: 0.1}}\n", {"basin", "'xdot'", "not a section state", "xd"}},
      {"basin: {starts: 4, spread: {xd: 0}}\n", {"basin.spread.xd"}},
      {"basin: {starts: 4, spread: {}}\n", {"basin.spread", "names no state"}},
      {"basin: {starts: 4, strides: 10, period_max: 8}\n", {"basin", "10 strides", "at least 16"}},
      {"basin: {starts: 4, check_starts: 5}\n", {"basin.check_starts", "5"}},
      {"basin: {starts: 4, plot_axes: [q1]}\n", {"basin", "'q1'", "not a spread state"}},
      {"basin: {starts: 4, plot_axes: [xd, z, phi]}\n", {"basin.plot_axes", "one or two"}},
      {"basin: {starts: 4, states: [z, zz]}\n", {"basin", "distance state 'zz'"}},
      {"basin: {starts: 4, states: [z, z]}\n", {"basin.states[1]", "twice"}},
      {"basin: {starts: 4, envelope_margin: -1}\n", {"basin.envelope_margin", "-1"}},
      {"basin: {starts: 4, colour: red}\n", {"'basin.colour'", "is unknown"}},
      {"acceptance: {basin_returned_min: 0.9}\n", {"acceptance.basin_returned_min", "basin.starts"}},
      {"basin: {starts: 4}\nacceptance: {basin_returned_min: 1.5}\n",
       {"acceptance.basin_returned_min", "1.5"}},
      {"acceptance: {beat_start: [speed]}\n", {"acceptance.beat_start[0]", "'speed'", "speed_rms"}},
      {"acceptance: {beat_start: [pitch, pitch]}\n", {"acceptance.beat_start[1]", "twice"}},
      {"acceptance: {beat_start: speed_rms}\n", {"acceptance.beat_start", "list"}},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.text);
    const std::string msg = errorOf<StudyError>([&] { parse(b.text); });
    EXPECT_EQ(msg.rfind("basin.yaml", 0), 0u) << msg;
    for (const auto& e : b.expected) EXPECT_NE(msg.find(e), std::string::npos) << e << " in: " << msg;
  }
}

/// A run whose hops have the given speeds and pitch peaks.
sim::SpeedRun handMadeRun(double desired, const std::vector<double>& speeds,
                          const std::vector<double>& pitch_peaks, bool fell = false) {
  sim::SpeedRun r;
  r.desired_speed = desired;
  r.metrics.fell = fell;
  for (size_t k = 0; k < speeds.size(); ++k) {
    sim::HopRecord h;
    h.forward_speed = speeds[k];
    h.pitch_max = pitch_peaks[k];
    h.pitch_min = pitch_peaks[k] - 0.1;
    r.result.summary.hops.push_back(h);
  }
  r.metrics.pitch_max = *std::max_element(pitch_peaks.begin(), pitch_peaks.end());
  r.metrics.pitch_min = *std::min_element(pitch_peaks.begin(), pitch_peaks.end()) - 0.1;
  return r;
}

TEST(BeatStartTest, MeasuresAreTheAnalyticOnesAndOnlyStrictlyBetterWins) {
  Study s = parse("scenario: {window: 4}\nacceptance: {beat_start: [speed_rms, hop_variation, pitch]}\n");
  // Start: speeds alternate 1.0/1.2 around 1.1 (RMS error 0.1, changes of
  // 0.2: variation 0.2), flat pitch peaks. Best: steady 1.05 (error 0.05,
  // variation 0), pitch peaks alternating by 0.1 (variation 0.1).
  const sim::SpeedRun start = handMadeRun(1.1, {0.5, 1.0, 1.2, 1.0, 1.2}, {0, 0, 0, 0, 0});
  const sim::SpeedRun best = handMadeRun(1.1, {1.05, 1.05, 1.05, 1.05, 1.05}, {0, 0.1, 0, 0.1, 0});
  const std::vector<BeatStartRow> rows = beatStartRows(s, start, best);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].measure, "speed_rms");
  EXPECT_NEAR(rows[0].start, 0.1, 1e-12);
  EXPECT_NEAR(rows[0].best, 0.05, 1e-12);
  EXPECT_TRUE(rows[0].beaten);
  EXPECT_NEAR(rows[1].start, 0.2, 1e-12);   // RMS of three changes of 0.2
  EXPECT_NEAR(rows[1].best, 0.1, 1e-12);    // pitch-peak changes of 0.1
  EXPECT_TRUE(rows[1].beaten);
  EXPECT_NEAR(rows[2].start, 0.1, 1e-12);   // max 0 − min (0 − 0.1)
  EXPECT_NEAR(rows[2].best, 0.2, 1e-12);
  EXPECT_FALSE(rows[2].beaten);
  const std::string sentence = beatStartSentence(s, rows);
  EXPECT_NE(sentence.find("does NOT beat its start"), std::string::npos) << sentence;
  EXPECT_NE(sentence.find("pitch excursion"), std::string::npos) << sentence;
  // A set equal to its start does not beat it; a start that fell is beaten
  // by a set that did not, and a set that fell beats nothing.
  for (const BeatStartRow& r : beatStartRows(s, start, start)) EXPECT_FALSE(r.beaten) << r.measure;
  const sim::SpeedRun fell = handMadeRun(1.1, {1.0, 1.2, 1.0, 1.2}, {0, 0, 0, 0}, true);
  for (const BeatStartRow& r : beatStartRows(s, fell, best)) {
    EXPECT_TRUE(std::isnan(r.start));
    EXPECT_TRUE(r.beaten) << r.measure;
  }
  for (const BeatStartRow& r : beatStartRows(s, start, fell)) EXPECT_FALSE(r.beaten) << r.measure;
  s.acceptance.beat_start = {"speed_rms"};
  EXPECT_EQ(beatStartSentence(s, beatStartRows(s, start, best)).rfind("The tuned set beats its start", 0), 0u);
}

// One evaluation (Nelder–Mead starts at the start set): the best set is the
// period-one 1.0 m/s gait of the library's start, which has a cycle. A small
// regression (4 pairs, one amplitude) and a basin of 4 starts over 16
// strides; the check re-runs the first 2.
const char kBasinStudy[] =
    "name: basin-probe\n"
    "start: studies/tuning/starts/period_one_1ms.yaml\n"
    "parameters:\n"
    "  k_f: {lower: 0.0, upper: 0.2}\n"
    "scenario: {duration: 1.2, window: 2}\n"
    "algorithm: {name: neldermead, max_evaluations: 1}\n"
    "stability: {method: regression, settle: 12, orbit: 4, pairs: 4, amplitude: 0.1,\n"
    "            accuracy: 1.0e-6}\n"
    "basin: {starts: 4, strides: 16, check_starts: 2, states: [z, xd, phi, phid],\n"
    "        return_tolerance: 0.001, envelope_margin: 1.5}\n"
    "acceptance: {duration: 1.5}\n";

class StudyBasinRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = std::make_unique<ScratchDir>("study-basin");
    results_ = *scratch_ / "results/basin-probe";
    const Study study = parseStudy(kBasinStudy, "basin.yaml", sourceResolver());
    StudyRunOptions o;
    o.out = results_;
    o.progress = false;
    o.resolve = sourceResolver();
    runStudy(study, o);
  }
  static void TearDownTestSuite() { scratch_.reset(); }
  static CheckReport check(const std::string& dir) {
    CheckOptions o;
    o.progress = false;
    o.resolve = sourceResolver();
    return checkStudyResults(dir, o);
  }
  static std::string copyOfResults(const std::string& name) {
    const std::string dir = *scratch_ / ("results/" + name);
    fs::copy(results_, dir, fs::copy_options::recursive);
    return dir;
  }
  static const CheckRow* row(const CheckReport& r, const std::string& prefix) {
    for (const CheckRow& x : r.rows)
      if (x.criterion.rfind(prefix, 0) == 0) return &x;
    return nullptr;
  }
  static std::unique_ptr<ScratchDir> scratch_;
  static std::string results_;
};

std::unique_ptr<ScratchDir> StudyBasinRunTest::scratch_;
std::string StudyBasinRunTest::results_;

TEST_F(StudyBasinRunTest, TheReportPhaseWritesTheBasinBesideTheStabilityReport) {
  const json summary = json::parse(readFile(results_ + "/summary.json"));
  ASSERT_TRUE(summary.contains("basin")) << summary.dump(2);
  const json& b = summary["basin"];
  ASSERT_FALSE(b.contains("skipped")) << b.dump();
  EXPECT_EQ(b["starts"], 4);
  int total = 0;
  for (const char* k : {"returned", "periodic", "wandering", "fell"}) {
    EXPECT_EQ(b[k]["of"], 4) << k;
    total += b[k]["count"].get<int>();
  }
  EXPECT_EQ(total, 4);  // every start is in exactly one class
  // The returned tolerance is max(requested, 1.5 × the gait's own excursion).
  const double envelope = b.at("gait_envelope").get<double>();
  EXPECT_GT(envelope, 0);
  EXPECT_DOUBLE_EQ(b.at("return_tolerance").get<double>(), std::max(0.001, 1.5 * envelope));
  const json stability = json::parse(readFile(results_ + "/stability/stability.json"));
  ASSERT_TRUE(stability.contains("basin_monte_carlo"));
  EXPECT_EQ(stability["basin_monte_carlo"]["points"].size(), 4u);
  EXPECT_EQ(stability["basin_monte_carlo"]["returned"], b["returned"]);
  EXPECT_NE(readFile(results_ + "/stability/stability.md").find("Monte Carlo"), std::string::npos);
  const std::string csv = readFile(results_ + "/stability/basin_mc.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);  // header + 4 starts
  bool replay = false;
  for (const auto& e : fs::directory_iterator(results_ + "/stability"))
    replay = replay || e.path().filename().string().rfind("basin_start_", 0) == 0;
  EXPECT_TRUE(replay);
  EXPECT_NE(readFile(results_ + "/comparison.md").find("basin (Monte Carlo): returned"),
            std::string::npos);
}

TEST_F(StudyBasinRunTest, CheckReRunsTheFirstStartsAndFailsOnAChangedRecord) {
  const CheckReport fresh = check(results_);
  const CheckRow* same = row(fresh, "reproduces: basin outcomes of the first 2 starts");
  ASSERT_NE(same, nullptr) << fresh.table();
  EXPECT_TRUE(same->pass) << fresh.table();
  EXPECT_TRUE(fresh.pass()) << fresh.table();

  // Start 1's recorded outcome changed: the re-run no longer matches it.
  const std::string dir = copyOfResults("changed-outcome");
  json st = json::parse(readFile(dir + "/stability/stability.json"));
  json& p = st["basin_monte_carlo"]["points"][1];
  p["outcome"] = p["outcome"] == "returned" ? "wandering" : "returned";
  writeFile(dir + "/stability/stability.json", st.dump(2));
  const CheckReport changed = check(dir);
  const CheckRow* r = row(changed, "reproduces: basin outcomes of the first 2 starts");
  ASSERT_NE(r, nullptr) << changed.table();
  EXPECT_FALSE(r->pass);
  EXPECT_NE(r->now.find("1 differ; start 1"), std::string::npos) << r->now;
}

TEST_F(StudyBasinRunTest, TheRecordedShareIsHeldToItsBound) {
  const std::string dir = copyOfResults("share-bound");
  json summary = json::parse(readFile(dir + "/summary.json"));
  summary["basin"]["returned"]["fraction"] = 0.5;
  writeFile(dir + "/summary.json", summary.dump(2));
  std::string study = readFile(dir + "/study.yaml");
  study.replace(study.find("\nacceptance:\n"), 13, "\nacceptance:\n  basin_returned_min: 0.75\n");
  writeFile(dir + "/study.yaml", study);
  const CheckReport r = check(dir);
  const CheckRow* bound = row(r, "basin: returned share of 4 starts >= 0.75");
  ASSERT_NE(bound, nullptr) << r.table();
  EXPECT_FALSE(bound->pass);
  EXPECT_EQ(bound->now, "0.5");
}

TEST_F(StudyBasinRunTest, AStatedShortfallTurnsItsFailingRowsIntoWarningsButNotReproduction) {
  const std::string dir = copyOfResults("shortfall");
  json summary = json::parse(readFile(dir + "/summary.json"));
  summary["basin"]["returned"]["fraction"] = 0.5;
  writeFile(dir + "/summary.json", summary.dump(2));
  json st = json::parse(readFile(dir + "/stability/stability.json"));
  json& p = st["basin_monte_carlo"]["points"][0];
  p["outcome"] = p["outcome"] == "returned" ? "wandering" : "returned";
  writeFile(dir + "/stability/stability.json", st.dump(2));
  std::string study = readFile(dir + "/study.yaml");
  study.replace(study.find("\nacceptance:\n"), 13,
                "\nacceptance:\n  basin_returned_min: 0.75\n  shortfall:\n"
                "    - {speed: 1.0, criteria: [basin], reason: \"a probe's reason\"}\n");
  writeFile(dir + "/study.yaml", study);
  const CheckReport r = check(dir);
  const CheckRow* bound = row(r, "basin: returned share of 4 starts >= 0.75");
  ASSERT_NE(bound, nullptr) << r.table();
  EXPECT_TRUE(bound->pass);
  EXPECT_TRUE(bound->warning);
  EXPECT_NE(bound->now.find("known shortfall, acceptance.shortfall: a probe's reason"), std::string::npos)
      << bound->now;
  const CheckRow* same = row(r, "reproduces: basin outcomes");
  ASSERT_NE(same, nullptr);
  EXPECT_FALSE(same->pass);  // a changed record is never excused
  EXPECT_EQ(r.failures(), 1) << r.table();
}

TEST(StudyShortfallTest, IsReadStrictlyAndRoundTrips) {
  const std::string lib =
      "scenario: {speeds: [0.5, 1.0]}\n"
      "acceptance:\n  shortfall:\n"
      "    - {speed: 1.0, criteria: [speed_error, push_recovery], reason: \"saturates\"}\n";
  const Study s = parse(lib);
  ASSERT_EQ(s.acceptance.shortfall.size(), 1u);
  EXPECT_EQ(s.acceptance.shortfall[0].speed, 1.0);
  EXPECT_EQ(s.acceptance.shortfall[0].criteria,
            (std::vector<std::string>{"speed_error", "push_recovery"}));
  EXPECT_NE(s.acceptance.shortfallAt(1.0), nullptr);
  EXPECT_EQ(s.acceptance.shortfallAt(0.5), nullptr);
  const std::string y = toYaml(s);
  EXPECT_EQ(toYaml(parseStudy(y, "resolved.yaml", sourceResolver())), y);
  const std::vector<std::pair<std::string, std::vector<std::string>>> bad = {
      {"    - {speed: 0.75, criteria: [basin], reason: x}\n", {"shortfall[0].speed", "0.75", "0.5, 1"}},
      {"    - {speed: 1.0, criteria: [pitch], reason: x}\n", {"criteria[0]", "'pitch'", "speed_error"}},
      {"    - {speed: 1.0, criteria: [basin]}\n", {"shortfall[0].reason", "missing"}},
      {"    - {speed: 1.0, criteria: [], reason: x}\n", {"shortfall[0].criteria", "non-empty"}},
      {"    - {speed: 1.0, criteria: [basin], reason: x}\n    - {speed: 1.0, criteria: [basin], reason: y}\n",
       {"shortfall[1].speed", "twice"}},
  };
  for (const auto& [entry, expected] : bad) {
    SCOPED_TRACE(entry);
    const std::string msg = errorOf<StudyError>([&] {
      parse("scenario: {speeds: [0.5, 1.0]}\nacceptance:\n  shortfall:\n" + entry);
    });
    for (const auto& e : expected) EXPECT_NE(msg.find(e), std::string::npos) << e << " in: " << msg;
  }
}

}  // namespace
}  // namespace hoptune::optimize
