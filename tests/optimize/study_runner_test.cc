// Tests of study_runner.h: the unit-box mapping (toPhysical and toUnit are
// inverse on linear and log parameters, the bounds map to 0 and 1),
// applyValues, the determinism of a whole study (1 and 2 OpenMP threads
// write byte-identical results; only run_info.json differs), the replay of
// a finished run from its checkpoint, and the refusals around checkpoints.
// The checkpoint file itself is tested in study_checkpoint_test.cc, the
// kill -9 resume of the real binary in study_resume_test.cc.
//
// Simulated time: about 20 s of Kenken in all (CMA-ES, 7 candidates of
// 1.2 s, twice; Nelder–Mead, 2 candidates of 1.2 s).
#include "optimize/study_runner.h"

#include <omp.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "controller/fsm_params.h"
#include "optimize/study.h"
#include "study_test_support.h"

namespace hoptune::optimize {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::errorOf;
using testing::readFile;
using testing::resolveInSource;
using testing::ScratchDir;
using testing::sourceResolver;
using testing::WorkingDirectory;

// ---------------------------------------------------------------------------
// The unit box (no simulation).

Study mappingStudy() {
  return parseStudy(
      "name: mapping-probe\n"
      "parameters:\n"
      "  k_f: {lower: 0.03, upper: 0.12}\n"
      "  k_p: {lower: 0.001, upper: 0.1, scale: log}\n"
      "  phi_d: {lower: -0.3, upper: 0.2}\n",
      "mapping.yaml", sourceResolver());
}

TEST(StudyRunnerTest, TheBoundsMapToZeroAndOne) {
  const Study s = mappingStudy();
  const std::vector<double> lower = {0.03, 0.001, -0.3}, upper = {0.12, 0.1, 0.2};
  // The bounds map to exactly 0 and 1.
  EXPECT_EQ(toUnit(s, lower), (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(toUnit(s, upper), (std::vector<double>{1, 1, 1}));
  // And back to the bounds: exactly for these linear ones; the log one goes
  // through exp(log(lower)), which lands 1 ulp above 0.001 (reported: u = 0
  // and 1 could return the bounds themselves), hence DOUBLE_EQ (4 ulp).
  const std::vector<double> at0 = toPhysical(s, {0, 0, 0}), at1 = toPhysical(s, {1, 1, 1});
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(at0[i], lower[i]) << i;
    EXPECT_DOUBLE_EQ(at1[i], upper[i]) << i;
    EXPECT_GE(at0[i], lower[i]) << i;  // never outside the bounds
    EXPECT_LE(at1[i], upper[i]) << i;
  }
  EXPECT_EQ(at0[0], lower[0]);
  EXPECT_EQ(at0[2], lower[2]);
  EXPECT_EQ(at1[0], upper[0]);
  EXPECT_EQ(at1[2], upper[2]);
  // Outside the box: clamped to the bounds, both ways.
  EXPECT_EQ(toPhysical(s, {-0.5, 1.5, -1}), (std::vector<double>{0.03, 0.1, -0.3}));
  EXPECT_EQ(toUnit(s, {0.5, 1e-6, 0.9}), (std::vector<double>{1, 0, 1}));
}

TEST(StudyRunnerTest, ToPhysicalAndToUnitAreInverse) {
  const Study s = mappingStudy();
  // The log parameter maps u = 1/2 to the geometric mean of its bounds and
  // the linear ones to the midpoint (to rounding: 1e-15 relative).
  const std::vector<double> mid = toPhysical(s, {0.5, 0.5, 0.5});
  EXPECT_NEAR(mid[0], 0.075, 1e-15 * 0.075);
  EXPECT_NEAR(mid[1], std::sqrt(0.001 * 0.1), 1e-15 * 0.01);
  EXPECT_NEAR(mid[2], -0.05, 1e-15);
  // Round trips on a grid. Tolerances: a linear round trip loses a few ulp
  // of the bound width; the log one goes through log and exp, which lose a
  // few ulp of ln(upper/lower) ≈ 4.6, i.e. about 1e-15 in u. 1e-13 keeps a
  // margin of 100 over that and is far below any step a search takes.
  for (int k = 0; k <= 20; ++k) {
    const double u = k / 20.0;
    const std::vector<double> v = toPhysical(s, {u, u, u});
    const std::vector<double> back = toUnit(s, v);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(back[i], u, 1e-13) << "parameter " << i << " at u = " << u;
      EXPECT_GE(v[i], s.parameters[i].lower);
      EXPECT_LE(v[i], s.parameters[i].upper);
    }
    // Monotone: the log parameter is spaced geometrically.
    if (k > 0 && k < 20) {
      const std::vector<double> prev = toPhysical(s, {u - 0.05, u - 0.05, u - 0.05});
      const std::vector<double> next = toPhysical(s, {u + 0.05, u + 0.05, u + 0.05});
      EXPECT_NEAR(v[1] / prev[1], next[1] / v[1], 1e-12);
      EXPECT_NEAR(v[0] - prev[0], next[0] - v[0], 1e-15);
    }
  }
  for (double value : {0.001, 0.0023, 0.01, 0.05, 0.1}) {
    const double back = toPhysical(s, toUnit(s, {0.03, value, 0}))[1];
    EXPECT_NEAR(back, value, 1e-13 * value) << value;
  }
}

TEST(StudyRunnerTest, ApplyValuesSetsOnlyTheTunedKeys) {
  const Study s = mappingStudy();
  const controller::FsmParams base = controller::readFsmParams(resolveInSource(s.start_file));
  const controller::FsmParams p = applyValues(s, base, {0.1, 0.02, -0.25});
  EXPECT_EQ(p.k_f, 0.1);
  EXPECT_EQ(p.k_p, 0.02);
  EXPECT_EQ(p.phi_d, -0.25);
  for (const auto& f : controller::kFsmParamFields) {
    const std::string key = f.key;
    if (key == "k_f" || key == "k_p" || key == "phi_d") continue;
    EXPECT_EQ(p.*(f.member), base.*(f.member)) << key;
  }
}

// ---------------------------------------------------------------------------
// Whole studies.

// CMA-ES with λ = 3 (two generations, each one batch that two threads
// share unevenly) on the baseline's k_f and θ_b; 1.2 s gives the baseline
// its two scored hops.
const char kCmaesStudy[] =
    "name: runner-probe\n"
    "parameters:\n"
    "  k_f: {lower: 0.03, upper: 0.12}\n"
    "  theta_b: {lower: 0.1, upper: 0.3}\n"
    "scenario: {duration: 1.2, window: 2}\n"
    "algorithm: {name: cmaes, population: 3, max_evaluations: 6, seed: 5}\n";

StudyRunOptions quietOptions(const std::string& out) {
  StudyRunOptions o;
  o.out = out;
  o.progress = false;
  o.report_stability = false;  // Poincaré report: tens of strides, not needed here
  o.compare = false;           // acceptance-length runs: not needed here
  o.resolve = sourceResolver();
  return o;
}

json readJson(const std::string& path) { return json::parse(readFile(path)); }

int simulatedEvaluations(const std::string& dir) {
  return readJson(dir + "/run_info.json").at("speeds").at(0).at("simulated_evaluations").get<int>();
}

// The files a results folder must reproduce exactly (run_info.json holds
// threads and wall times and is the one file allowed to differ).
const char* const kReproducedFiles[] = {"history.csv",     "best_params.yaml", "summary.json",
                                        "study.yaml",      "checkpoint.json",  "study_info.json",
                                        "convergence.dat"};

TEST(StudyRunnerTest, OneAndTwoThreadsWriteByteIdenticalResults) {
  ScratchDir dir("study-threads");
  WorkingDirectory cwd(dir.path());  // c-cmaes writes its files here
  const Study study = parseStudy(kCmaesStudy, "runner.yaml", sourceResolver());
  const int saved = omp_get_max_threads();
  StudyOutcome outcome[2];
  std::vector<int> checkpoints[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    StudyRunOptions o = quietOptions(dir / ("t" + std::to_string(threads)));
    o.after_checkpoint = [&, threads](int n) { checkpoints[threads - 1].push_back(n); };
    outcome[threads - 1] = runStudy(study, o);
  }
  omp_set_num_threads(saved);

  const std::string a = dir / "t1", b = dir / "t2";
  for (const char* f : kReproducedFiles) {
    ASSERT_TRUE(fs::exists(a + "/" + f)) << f;
    EXPECT_EQ(readFile(a + "/" + f), readFile(b + "/" + f))
        << f << " differs between 1 and 2 threads";
  }
  // The thread count did take effect.
  EXPECT_EQ(readJson(a + "/run_info.json").at("threads"), 1);
  EXPECT_EQ(readJson(b + "/run_info.json").at("threads"), 2);

  // The outcome is meaningful: the budget was spent, most candidates hopped,
  // and the best is one of the candidates of the history.
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(outcome[k].speeds.size(), 1u);
    const SpeedOutcome& so = outcome[k].speeds[0];
    EXPECT_EQ(so.evaluations, study.algorithm.max_evaluations);
    EXPECT_LT(so.failed, so.evaluations) << "every candidate failed: a weak determinism test";
    EXPECT_FALSE(so.best.failed) << so.best.reason;
    // Checkpointed after every simulated candidate, counting up by one; the
    // start point is simulated too unless the search proposed it.
    const int sim = simulatedEvaluations(k == 0 ? a : b);
    ASSERT_EQ(static_cast<int>(checkpoints[k].size()), sim);
    for (int i = 0; i < sim; ++i) EXPECT_EQ(checkpoints[k][i], i + 1);
    EXPECT_GE(sim, study.algorithm.max_evaluations);
    EXPECT_LE(sim, study.algorithm.max_evaluations + 1);
  }
  EXPECT_EQ(outcome[0].speeds[0].best_values, outcome[1].speeds[0].best_values);
  EXPECT_EQ(outcome[0].speeds[0].best.cost, outcome[1].speeds[0].best.cost);
  // best_params.yaml holds the best values exactly.
  const controller::FsmParams best = controller::readFsmParams(a + "/best_params.yaml");
  EXPECT_EQ(best.k_f, outcome[0].speeds[0].best_values[0]);
  EXPECT_EQ(best.theta_b, outcome[0].speeds[0].best_values[1]);
  // No c-cmaes file was left behind.
  EXPECT_FALSE(fs::exists(dir / "actparcmaes.par"));
}

// Nelder–Mead from the start set, two candidates.
const char kSmallStudy[] =
    "name: replay-probe\n"
    "parameters:\n"
    "  k_f: {lower: 0.03, upper: 0.12}\n"
    "scenario: {duration: 1.2, window: 2}\n"
    "algorithm: {name: neldermead, max_evaluations: 2}\n";

TEST(StudyRunnerTest, ResumingAFinishedRunAnswersEverythingFromTheCheckpoint) {
  ScratchDir dir("study-replay");
  const Study study = parseStudy(kSmallStudy, "replay.yaml", sourceResolver());
  const std::string out = dir / "run";
  runStudy(study, quietOptions(out));
  ASSERT_EQ(simulatedEvaluations(out), 2);
  std::vector<std::string> before;
  for (const char* f : kReproducedFiles) before.push_back(readFile(out + "/" + f));

  StudyRunOptions o = quietOptions(out);
  o.resume = true;
  int checkpoints = 0;
  o.after_checkpoint = [&](int) { ++checkpoints; };
  const StudyOutcome again = runStudy(study, o);
  EXPECT_EQ(simulatedEvaluations(out), 0) << "a replay must not simulate";
  EXPECT_EQ(checkpoints, 0);
  EXPECT_EQ(again.speeds.at(0).evaluations, 2);
  for (size_t i = 0; i < before.size(); ++i)
    EXPECT_EQ(readFile(out + "/" + kReproducedFiles[i]), before[i]) << kReproducedFiles[i];
}

TEST(StudyRunnerTest, ReportOnlyStabilitySettingsDoNotInvalidateTheCheckpoint) {
  // kSmallStudy has no stability weight and no radius constraint: the
  // evaluator computes no radius, so the stability section only shapes the
  // report, and a finished search resumes under other analysis settings.
  ScratchDir dir("study-report-only");
  const std::string out = dir / "run";
  runStudy(parseStudy(kSmallStudy, "replay.yaml", sourceResolver()), quietOptions(out));
  ASSERT_EQ(simulatedEvaluations(out), 2);
  StudyRunOptions o = quietOptions(out);
  o.resume = true;
  const std::string reanalysed = std::string(kSmallStudy) +
      "stability: {accuracy: 1.0e-6, settle: 5, method: regression, amplitude: 0.05}\n";
  const StudyOutcome again = runStudy(parseStudy(reanalysed, "replay.yaml", sourceResolver()), o);
  EXPECT_EQ(simulatedEvaluations(out), 0) << "report-only settings must not re-run the search";
  EXPECT_EQ(again.speeds.at(0).evaluations, 2);
}

TEST(StudyRunnerTest, AnExistingCheckpointIsNeverOverwrittenWithoutResumeOrFresh) {
  // Refused before anything is simulated or written.
  ScratchDir dir("study-refuse");
  const Study study = parseStudy(kSmallStudy, "replay.yaml", sourceResolver());
  const std::string cp = dir / "checkpoint.json";
  const std::string content = "{\"format\": \"hoptune-checkpoint-2\", \"precious\": true}\n";
  testing::writeFile(cp, content);
  const std::string msg = errorOf<StudyError>([&] { runStudy(study, quietOptions(dir.path())); });
  EXPECT_NE(msg.find(cp), std::string::npos) << msg;
  EXPECT_NE(msg.find("--resume"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--fresh"), std::string::npos) << msg;
  EXPECT_EQ(readFile(cp), content);
  EXPECT_FALSE(fs::exists(dir / "study.yaml"));
  EXPECT_FALSE(fs::exists(dir / "history.csv"));
}

TEST(StudyRunnerTest, ResumeRefusesAMissingForeignOrBrokenCheckpoint) {
  ScratchDir dir("study-badresume");
  const Study study = parseStudy(kSmallStudy, "replay.yaml", sourceResolver());
  StudyRunOptions o = quietOptions(dir.path());
  o.resume = true;
  const std::string cp = dir / "checkpoint.json";

  std::string msg = errorOf<StudyError>([&] { runStudy(study, o); });
  EXPECT_NE(msg.find("no checkpoint"), std::string::npos) << msg;

  testing::writeFile(cp, "{\"format\": \"hoptune-checkpoint-2\", \"study_hash\": "
                         "\"0123456789abcdef\", \"speeds\": {}}\n");
  msg = errorOf<StudyError>([&] { runStudy(study, o); });
  EXPECT_NE(msg.find("different version of the study"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0123456789abcdef"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--fresh"), std::string::npos) << msg;

  testing::writeFile(cp, "{\"format\": \"hoptune-checkpoint-2\", \"speeds\": [");  // torn write
  msg = errorOf<StudyError>([&] { runStudy(study, o); });
  EXPECT_NE(msg.find("not valid JSON"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--fresh"), std::string::npos) << msg;

  testing::writeFile(cp, "{\"format\": \"something-else\"}\n");
  msg = errorOf<StudyError>([&] { runStudy(study, o); });
  EXPECT_NE(msg.find("unknown checkpoint format"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir / "history.csv"));
}

// --report-only: the reports of the search already in a folder are made
// again without searching. With the same study they come out byte for byte
// as the full run wrote them; with a changed report-side setting (here the
// acceptance duration, which is not in the checkpoint hash) only the chosen
// speed's report changes; the search's files are never touched; and a study
// that searches differently, an edited best set or an unknown speed is
// refused before anything is written.
TEST(StudyRunnerTest, ReportOnlyRedoesTheReportsOfTheSearchInTheFolder) {
  ScratchDir dir("study-report-only");
  const char* text =
      "name: report-probe\n"
      "parameters:\n"
      "  k_f: {lower: 0.03, upper: 0.12}\n"
      "scenario: {speeds: [0.5, 1.0], duration: 1.2, window: 2}\n"
      "algorithm: {name: neldermead, max_evaluations: 1}\n"
      "acceptance: {duration: 1.5}\n";
  const Study study = parseStudy(text, "report.yaml", sourceResolver());
  const std::string out = dir / "run";
  StudyRunOptions o = quietOptions(out);
  o.compare = true;  // the acceptance runs are the report here
  runStudy(study, o);
  auto snapshot = [&] {
    std::map<std::string, std::string> files;
    for (const char* f : {"checkpoint.json", "run_info.json", "library.md", "study.yaml"})
      files[f] = readFile(out + "/" + f);
    for (const char* v : {"v_0.50", "v_1.00"})
      for (const char* f : {"summary.json", "history.csv", "best_params.yaml", "comparison.md",
                            "convergence.dat"})
        files[std::string(v) + "/" + f] = readFile(out + "/" + v + "/" + f);
    return files;
  };
  const auto before = snapshot();

  StudyRunOptions r = o;
  r.report_only = true;
  runStudy(study, r);
  EXPECT_EQ(snapshot(), before) << "the same study re-reports exactly what the run wrote";
  EXPECT_EQ(readJson(out + "/study_info.json").at("search_git_revision"), "unknown");

  // Acceptance runs of 1.8 s at 1.0 m/s only (the baseline falls at 1.9 s
  // there on the model with stiction; the test is about the re-report).
  const Study longer = parseStudy(std::string(text).replace(std::string(text).find("duration: 1.5"),
                                                            13, "duration: 1.8"),
                                  "report.yaml", sourceResolver());
  r.report_speeds = {1.0};
  runStudy(longer, r);
  const auto after = snapshot();
  for (const auto& [f, content] : before) {
    const bool rereported = f == "v_1.00/summary.json" || f == "v_1.00/comparison.md" ||
                            f == "library.md" || f == "study.yaml";
    if (rereported)
      EXPECT_NE(after.at(f), content) << f << " should have been re-reported";
    else
      EXPECT_EQ(after.at(f), content) << f << " belongs to the search or to another speed";
  }
  const json was = json::parse(before.at("v_1.00/summary.json"));
  const json now = readJson(out + "/v_1.00/summary.json");
  EXPECT_EQ(now.at("acceptance_run").at("duration").get<double>(), 1.8);
  EXPECT_LT(was.at("acceptance_run").at("duration").get<double>(), 1.8);
  for (const char* k : {"best", "start", "best_params", "evaluations", "stop_reason"})
    EXPECT_EQ(now.at(k), was.at(k)) << k << " is the search's, not the report's";

  // Refusals, each before anything is written.
  const auto settled = snapshot();
  std::string msg = errorOf<StudyError>([&] {
    runStudy(parseStudy(std::string(text).replace(std::string(text).find("max_evaluations: 1"), 18,
                                                  "max_evaluations: 2"),
                        "report.yaml", sourceResolver()),
             r);
  });
  EXPECT_NE(msg.find("searches differently from " + out + "/study.yaml"), std::string::npos) << msg;
  StudyRunOptions unknown = r;
  unknown.report_speeds = {0.7};
  msg = errorOf<StudyError>([&] { runStudy(longer, unknown); });
  EXPECT_NE(msg.find("--speed 0.7: not a speed of the study (its speeds: 0.5, 1)"),
            std::string::npos)
      << msg;
  StudyRunOptions no_report = o;
  no_report.report_speeds = {1.0};
  msg = errorOf<StudyError>([&] { runStudy(longer, no_report); });
  EXPECT_NE(msg.find("needs --report-only"), std::string::npos) << msg;
  StudyRunOptions elsewhere = r;
  elsewhere.out = dir / "empty";
  msg = errorOf<StudyError>([&] { runStudy(longer, elsewhere); });
  EXPECT_NE(msg.find("needs the results of a finished run in " + elsewhere.out), std::string::npos)
      << msg;
  EXPECT_EQ(snapshot(), settled);
  // An edited best set is not the search's result.
  std::string edited = settled.at("v_1.00/best_params.yaml");
  const size_t at = edited.find("k_f: ");
  ASSERT_NE(at, std::string::npos);
  edited.replace(at, edited.find('\n', at) - at, "k_f: 0.1111");
  testing::writeFile(out + "/v_1.00/best_params.yaml", edited);
  // Every speed, with a study whose acceptance differs again: refused before
  // 0.5 m/s (fine) is re-reported or the study is rewritten.
  const Study shorter = parseStudy(std::string(text).replace(std::string(text).find("duration: 1.5"),
                                                             13, "duration: 1.0"),
                                   "report.yaml", sourceResolver());
  StudyRunOptions all = r;
  all.report_speeds.clear();
  msg = errorOf<StudyError>([&] { runStudy(shorter, all); });
  EXPECT_NE(msg.find("v_1.00/best_params.yaml: k_f is not the value summary.json records"),
            std::string::npos)
      << msg;
  for (const char* f : {"study.yaml", "library.md", "v_0.50/summary.json", "v_1.00/summary.json"})
    EXPECT_EQ(readFile(out + "/" + f), settled.at(f)) << f;
}

}  // namespace
}  // namespace hoptune::optimize
