// Tests of study_reports.h on hand-made results (no simulation): history.csv
// and convergence.dat, and a gait library's library.md, library.dat and
// figures (library, library_gains): rows in ascending speed whatever the tuning order, the reach
// stopping at the first fall, the fastest gait (the first tuned on a tie),
// the second-cloud footnote, and the plot's key naming the study's
// acceptance duration.
#include "optimize/study_reports.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/process.h"
#include "optimize/study.h"
#include "study_test_support.h"

namespace hoptune::optimize {
namespace {

using nlohmann::json;
using testing::sourceResolver;

/// A gait library of three speeds, tuned in the order 1.0, 0.5, 0.75.
Study libraryStudy(const std::string& extra = "") {
  return parseStudy(
      "name: reports-probe\n"
      "parameters:\n"
      "  k_f: {lower: 0.03, upper: 0.12}\n"
      "scenario: {speeds: [1.0, 0.5, 0.75], duration: 1.2, window: 2}\n"
      "algorithm: {name: neldermead, max_evaluations: 4}\n" +
          extra,
      "reports.yaml", sourceResolver());
}

/// The outcome of one library speed whose acceptance run made `mean_speed`
/// [m/s] and fell or not; `radius` NaN for a gait without a cycle.
SpeedOutcome speedOutcome(double speed, double mean_speed, bool fell, double radius) {
  SpeedOutcome s;
  s.speed = speed;
  s.summary["acceptance_run"] = {{"fell", fell},          {"mean_speed", mean_speed},
                                 {"speed_rms", 0.125},    {"mean_period", 0.5},
                                 {"pitch_min", -0.1},     {"pitch_max", 0.2},
                                 {"cost_of_transport", 4.5}};
  s.summary["spectral_radius"] = std::isfinite(radius) ? json(radius) : json(nullptr);
  return s;
}

TEST(StudyReportsTest, HistoryCsvWritesEveryEvaluationAndKeepsTheReasonInOneCell) {
  const Study study = libraryStudy();
  EvaluationRecord ok;
  ok.u = {0.5};
  ok.cost = 1.5;
  ok.penalized = 2.5;
  ok.constraints = {-0.25};
  ok.speed_rms = 0.125;
  EvaluationRecord fell = ok;
  fell.u = {1.0};
  fell.failed = true;
  fell.speed_rms = NAN;
  fell.reason = "v=1.00: fell, \"nose\"\nat t = 1";
  const std::string csv = historyCsv(study, {ok, fell}, {"pitch_max"});
  EXPECT_EQ(csv,
            "eval,cost,penalized,failed,k_f,speed_rms,mean_speed,period,pitch_min,pitch_max,"
            "cost_of_transport,spectral_radius,g_pitch_max,reason\n"
            "1,1.5,2.5,0,0.075,0.125000,,,,,,,-0.25,\n"
            "2,1.5,2.5,1,0.12,,,,,,,,-0.25,v=1.00: fell; ;nose;;at t = 1\n");
}

TEST(StudyReportsTest, ConvergenceDataCarriesTheBestSoFar) {
  std::vector<EvaluationRecord> history(3);
  history[0].penalized = 3;
  history[1].penalized = 5;
  history[1].failed = true;
  history[2].penalized = 1;
  EXPECT_EQ(convergenceData(history), "1 3 3 0\n2 5 3 1\n3 1 1 0\n");
}

TEST(StudyReportsTest, TheLibraryTableGoesUpInSpeedAndStatesTheReach) {
  const Study study = libraryStudy();
  // Tuned order 1.0, 0.5, 0.75; 0.75 falls, so the reach is 0.50 m/s even
  // though 1.0 does not fall. 1.0 and 0.5 tie on the fastest mean speed:
  // the one tuned first (1.0) is named.
  const std::vector<SpeedOutcome> speeds = {speedOutcome(1.0, 0.9, false, 0.5),
                                            speedOutcome(0.5, 0.9, false, NAN),
                                            speedOutcome(0.75, 0.7, true, NAN)};
  const std::string md = libraryMarkdown(study, speeds);
  const size_t a = md.find("| 0.50 |"), b = md.find("| 0.75 |"), c = md.find("| 1.00 |");
  ASSERT_NE(a, std::string::npos) << md;
  EXPECT_LT(a, b) << md;
  EXPECT_LT(b, c) << md;
  EXPECT_NE(md.find("| 0.75 | fell | 0.700 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 4.50 | 0.500 | [v_1.00](v_1.00/comparison.md) |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("every desired speed up to 0.50 m/s hops for 20 s without falling"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("is 0.90 m/s (at ẋ_d = 1.00 m/s, per-hop RMS error 0.12 m/s)"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("¹"), std::string::npos) << "no second cloud, no footnote";

  EXPECT_EQ(libraryData(speeds),
            "0.5 0.9 0.125 0 nan nan nan\n"
            "0.75 0.7 0.125 1 nan nan nan\n"
            "1 0.9 0.125 0 0.5 nan nan\n");
}

TEST(StudyReportsTest, ARadiusFromASecondCloudIsMarkedAndExplained) {
  const Study study =
      libraryStudy("stability: {method: regression, pairs: 12, pairs_undecided: 24}\n");
  std::vector<SpeedOutcome> speeds = {speedOutcome(1.0, 0.95, false, 0.8),
                                      speedOutcome(0.5, 0.5, false, NAN),
                                      speedOutcome(0.75, 0.7, false, 0.6)};
  speeds[0].summary["spectral_radius_lower"] = 0.61;
  speeds[0].summary["spectral_radius_upper"] = 0.97;
  speeds[0].summary["spectral_radius_first_cloud"] = {
      {"pairs", 12}, {"spectral_radius", 1.015}, {"lower", 0.59}, {"upper", 1.4}};
  const std::string md = libraryMarkdown(study, speeds);
  EXPECT_NE(md.find("spectral radius [90 % interval], reduced map"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.800 [0.61, 0.97] ¹ |"), std::string::npos) << md;
  EXPECT_NE(md.find("¹ From a second cloud of 24 pairs (`stability.pairs_undecided`), run "
                    "because the first cloud's interval contained 1: 1.00 m/s: 1.015 [0.59, "
                    "1.40] with 12 pairs.\n"),
            std::string::npos)
      << md;
  EXPECT_NE(libraryData(speeds).find("1 0.95 0.125 0 0.8 0.61 0.97\n"), std::string::npos);
  const std::string gp = libraryFigure(study, speeds).body;
  EXPECT_NE(gp.find("t 'spectral radius'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("t 'its interval'"), std::string::npos) << gp;
}

TEST(StudyReportsTest, ThePlotKeyNamesTheAcceptanceDuration) {
  const std::vector<SpeedOutcome> speeds = {speedOutcome(0.5, 0.5, true, NAN)};
  const common::Figure at_20 = libraryFigure(libraryStudy(), speeds);
  EXPECT_NE(at_20.body.find(" t 'fell within 20 s'"), std::string::npos) << at_20.body;
  const std::string at_2_5 =
      libraryFigure(libraryStudy("acceptance: {duration: 2.5}\n"), speeds).body;
  EXPECT_NE(at_2_5.find(" t 'fell within 2.5 s'"), std::string::npos) << at_2_5;
  // No gait with a cycle: no radius panel.
  EXPECT_EQ(at_20.body.find("spectral radius"), std::string::npos) << at_20.body;
  EXPECT_EQ(at_20.body.find("multiplot"), std::string::npos) << at_20.body;
  EXPECT_EQ(at_20.stem, "library");
  EXPECT_EQ(at_20.data, libraryData(speeds));
}

// Issue 21 item 5: library.png had two y-axes and its radius-1 line lay on
// the border. The radius now has its own panel, no second axis, and a y
// range that shows ρ = 1 inside the frame; keys sit outside the data.
TEST(StudyReportsTest, TheRadiusHasItsOwnPanelWithTheLineOneInsideTheFrame) {
  const std::vector<SpeedOutcome> speeds = {speedOutcome(0.5, 0.5, false, 0.5),
                                            speedOutcome(1.0, 0.9, false, 0.95)};
  const std::string gp = libraryFigure(libraryStudy(), speeds).body;
  EXPECT_NE(gp.find("set multiplot layout 2,1"), std::string::npos) << gp;
  EXPECT_EQ(gp.find("y2"), std::string::npos) << "a second y axis: " << gp;
  EXPECT_NE(gp.find("set yrange [0:1.2]"), std::string::npos) << gp;
  EXPECT_NE(gp.find(", 1 w l"), std::string::npos) << "no line ρ = 1: " << gp;
  EXPECT_NE(gp.find("set key outside"), std::string::npos) << gp;
  // A radius above 1.2 raises the top past it; radii over decades go to a log axis.
  const std::string high =
      libraryFigure(libraryStudy(), {speedOutcome(0.5, 0.5, false, 0.5),
                                     speedOutcome(1.0, 0.9, false, 2.0)})
          .body;
  EXPECT_NE(high.find("set yrange [0:2.2]"), std::string::npos) << high;
  const std::string decades =
      libraryFigure(libraryStudy(), {speedOutcome(0.5, 0.5, false, 0.8),
                                     speedOutcome(1.0, 0.9, false, 2300.0)})
          .body;
  EXPECT_NE(decades.find("set logscale y"), std::string::npos) << decades;
}

// The library's gains against speed: one series (and one panel) per tuned
// parameter, labelled with its key and unit, the bounds drawn, the data in
// ascending speed whatever the tuning order.
TEST(StudyReportsTest, LibraryGainsHaveOneSeriesPerTunedParameter) {
  const Study study = parseStudy(
      "name: gains-probe\n"
      "parameters:\n"
      "  k_f: {lower: 0.03, upper: 0.12}\n"
      "  k_p: {lower: 0.01, upper: 0.5}\n"
      "  phi_d: {lower: -0.1, upper: 0.1}\n"
      "scenario: {speeds: [1.0, 0.5], duration: 1.2, window: 2}\n"
      "algorithm: {name: neldermead, max_evaluations: 4}\n",
      "gains.yaml", sourceResolver());
  std::vector<SpeedOutcome> speeds = {speedOutcome(1.0, 0.9, false, NAN),
                                      speedOutcome(0.5, 0.5, false, NAN)};
  speeds[0].best_values = {0.1, 0.2, 0.05};
  speeds[1].best_values = {0.05, 0.3, -0.02};
  EXPECT_EQ(libraryGainsData(study, speeds),
            "# desired_speed k_f k_p phi_d\n"
            "0.5 0.05 0.3 -0.02\n"
            "1 0.1 0.2 0.05\n");
  const common::Figure fig = libraryGainsFigure(study, speeds);
  EXPECT_EQ(fig.stem, "library_gains");
  EXPECT_EQ(fig.data, libraryGainsData(study, speeds));
  auto count = [&](const std::string& what) {
    int n = 0;
    for (auto p = fig.body.find(what); p != std::string::npos; p = fig.body.find(what, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("plot 'library_gains.dat'"), 3) << fig.body;
  for (int column : {2, 3, 4})
    EXPECT_NE(fig.body.find("'library_gains.dat' u 1:" + std::to_string(column) + " "),
              std::string::npos)
        << column;
  EXPECT_NE(fig.body.find("set ylabel 'k_p (A/rad)'"), std::string::npos) << fig.body;
  EXPECT_NE(fig.body.find("set ylabel 'phi_d (rad)'"), std::string::npos) << fig.body;
  EXPECT_NE(fig.body.find("0.12 w l dt 2"), std::string::npos) << "no upper bound: " << fig.body;
  EXPECT_EQ(count("set xlabel 'desired speed ẋ_d (m/s)'"), 1);
  EXPECT_NE(libraryMarkdown(study, speeds).find("![tuned parameters against speed](library_gains.png)"),
            std::string::npos);
}

// Convergence: a log cost axis only for costs over more than a decade.
TEST(StudyReportsTest, ConvergenceUsesALogAxisOnlyOverDecades) {
  EvaluationRecord a, b;
  a.penalized = 2.0;
  b.penalized = 1.5;
  const common::Figure flat = convergenceFigure({a, b}, "flat");
  EXPECT_EQ(flat.body.find("logscale"), std::string::npos) << flat.body;
  EXPECT_EQ(flat.data, convergenceData({a, b}));
  b.penalized = 0.05;
  EXPECT_NE(convergenceFigure({a, b}, "steep").body.find("set logscale y"), std::string::npos);
}

// End to end with gnuplot: the library's two figures render to PNG and SVG
// beside their kept script and data.
TEST(StudyReportsTest, LibraryFiguresRenderToPngAndSvg) {
  if (!common::programOnPath("gnuplot")) GTEST_SKIP() << "gnuplot is not installed";
  std::vector<SpeedOutcome> speeds = {speedOutcome(0.5, 0.45, false, 0.6),
                                      speedOutcome(1.0, 0.9, false, 0.97),
                                      speedOutcome(1.5, 1.2, true, NAN)};
  for (auto& s : speeds) s.best_values = {0.03 + 0.05 * s.speed};
  std::vector<EvaluationRecord> history(2);
  history[0].penalized = 3.0;
  history[1].penalized = 2.0;
  const std::string dir = ::testing::TempDir() + "hoptune_library_figures_" +
                          std::to_string(::getpid());
  for (const common::Figure& f : {libraryFigure(libraryStudy(), speeds),
                                  libraryGainsFigure(libraryStudy(), speeds),
                                  convergenceFigure(history, "probe")}) {
    ASSERT_EQ(common::writeFigure(f, dir), "") << f.stem;
    for (const std::string& ext : common::figureExtensions())
      EXPECT_TRUE(std::filesystem::exists(dir + "/" + f.stem + ext)) << f.stem << ext;
  }
  if (std::getenv("HOPTUNE_KEEP_TEST_FIGURES") == nullptr) std::filesystem::remove_all(dir);
}

// Issue 21 item 4: the tiny study's best set broke its 20° pitch
// constraint, and only summary.json said so. infeasibleNote is what the
// console, comparison.md and `hoptune check` flag it with.
TEST(StudyReportsTest, AnInfeasibleBestSetIsNamedWithItsViolations) {
  nlohmann::json feasible = {{"best", {{"feasible", true}, {"violations", nlohmann::json::object()}}}};
  EXPECT_EQ(infeasibleNote(feasible), "");
  EXPECT_EQ(infeasibleNote(nlohmann::json::object()), "");  // no record: nothing to flag

  nlohmann::json bad = {{"best", {{"feasible", false}, {"violations", {{"pitch_max", 1.2}}}}}};
  const std::string note = infeasibleNote(bad);
  EXPECT_NE(note.find("infeasible"), std::string::npos) << note;
  EXPECT_NE(note.find("pitch_max exceeded by 0.12 rad"), std::string::npos) << note;  // g in 0.1 rad

  nlohmann::json fell = {{"best", {{"feasible", false}, {"failure", "fell at t = 1.2 s"}}}};
  EXPECT_NE(infeasibleNote(fell).find("failed: fell at t = 1.2 s"), std::string::npos);

  // A summary written before the violations were recorded still flags it,
  // and history.csv's g_ columns of its best evaluation say which.
  nlohmann::json old = {{"best", {{"feasible", false}}}};
  EXPECT_NE(infeasibleNote(old).find("history.csv"), std::string::npos) << infeasibleNote(old);
  const std::string history =
      "eval,cost,penalized,failed,k_f,g_pitch_max,g_pitch_min,reason\n"
      "1,1.5,2.5,0,0.1,-3,0.5,\n"
      "2,1.2,1.2,0,0.1,-2,-1,\n";
  EXPECT_EQ(violationsFromHistory(history, 1), (nlohmann::json{{"pitch_min", 0.5}}));
  EXPECT_EQ(violationsFromHistory(history, 2), nlohmann::json::object());
  EXPECT_EQ(violationsFromHistory(history, 7), nlohmann::json::object());
  old["best"]["violations"] = violationsFromHistory(history, 1);
  EXPECT_NE(infeasibleNote(old).find("pitch_min exceeded by 0.05 rad"), std::string::npos)
      << infeasibleNote(old);
}

}  // namespace
}  // namespace hoptune::optimize
