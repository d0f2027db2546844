// Tests of the run figures of run_output.h (issue 21 item 5, paper-ready
// plots): the states script labels every time axis and keeps its key off
// the traces, shades the stances and draws the desired speed; the speed per
// hop and the phase portrait; the stick figures are drawn in one world frame
// (the hip advances across snapshots of a forward-hopping run); and, with
// gnuplot, every figure writes its PNG, SVG and kept script.
#include "sim/run_output.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/process.h"
#include "controller/fsm_params.h"
#include "sim/fsm_source.h"
#include "sim/simulation.h"
#include "test_util.h"

namespace hoptune::sim {
namespace {

namespace fs = std::filesystem;

std::string sourcePath(const std::string& relative) {
  return test::sourceDir() + "/" + relative;
}

constexpr double kDuration = 1.5;  // [s] the drop and two hops
constexpr double kSpeed = 0.75;    // [m/s] the baseline hops forward at this speed

/// One closed-loop forward-hopping run of the baseline from the 0.1 m drop,
/// shared by the tests (deterministic, so running it once changes nothing).
struct HopRun {
  ModelParams params = loadModelParams(sourcePath("studies/models/kenken.yaml"));
  KenkenModel model{params};
  RunResult result;
  HopRun() {
    controller::FsmParams p = controller::readFsmParams(sourcePath("studies/fsm_baseline.yaml"));
    p.xdot_d = kSpeed;
    FsmSource source(p);
    RunOptions opt;
    opt.duration = kDuration;
    result = runSimulation(model, &source, opt);
  }
};

const HopRun& hopRun() {
  static const HopRun run;
  return run;
}

RunPlotInfo info() {
  RunPlotInfo i;
  i.title = "probe";
  i.desired_speed = kSpeed;
  return i;
}

const common::Figure& figure(const std::vector<common::Figure>& figures, const std::string& stem) {
  for (const auto& f : figures)
    if (f.stem == stem) return f;
  ADD_FAILURE() << "no figure " << stem;
  static const common::Figure none;
  return none;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(sim_run_output, StanceIntervalsFollowTheFootSwitch) {
  std::vector<Sample> s(6);
  const bool on[] = {false, true, true, false, true, true};
  for (int k = 0; k < 6; ++k) {
    s[k].t = 0.1 * k;
    s[k].foot_switch = on[k];
  }
  const auto st = stanceIntervals(s);
  ASSERT_EQ(st.size(), 2u);
  EXPECT_DOUBLE_EQ(st[0].first, 0.1);
  EXPECT_DOUBLE_EQ(st[0].second, 0.2);
  EXPECT_DOUBLE_EQ(st[1].first, 0.4);
  EXPECT_DOUBLE_EQ(st[1].second, 0.5);  // still on at the end: closes at the last sample
}

// The complaint: no time-axis labels, legends over the traces, no
// desired-speed line, no stance shading.
TEST(sim_run_output, StatesLabelEveryTimeAxisKeepTheKeyOutsideAndShadeStances) {
  const HopRun& run = hopRun();
  const auto figures = runFigures(run.result, info());
  const common::Figure& states = figure(figures, "states");
  const std::string& gp = states.body;
  // The time label is set before the first panel and never unset, so every
  // panel's time axis carries it with its unit.
  const auto label = gp.find("set xlabel 'time t (s)'");
  ASSERT_NE(label, std::string::npos) << gp;
  EXPECT_LT(label, gp.find("\nplot "));
  EXPECT_EQ(gp.find("unset xlabel"), std::string::npos);
  EXPECT_EQ(count(gp, "set xlabel"), 1);
  EXPECT_EQ(count(gp, "\nplot "), 9);
  // Each panel has a y label with a unit (or the foot switch's on/off).
  EXPECT_EQ(count(gp, "set ylabel"), 9) << gp;
  EXPECT_NE(gp.find("set key outside"), std::string::npos) << gp;
  EXPECT_EQ(gp.find("set key right top"), std::string::npos) << gp;
  EXPECT_NE(gp.find("t 'desired ẋ_d = 0.75 m/s'"), std::string::npos) << gp;
  const auto stances = stanceIntervals(run.result.samples);
  ASSERT_GE(stances.size(), 2u) << "the run should hop";
  EXPECT_EQ(count(gp, " rect from "), static_cast<int>(stances.size())) << gp;
  EXPECT_NE(gp.find("t 'stance (foot switch on)'"), std::string::npos);
  // An open-loop run has no desired speed, and no line for one.
  RunPlotInfo open = info();
  open.desired_speed = std::nan("");
  EXPECT_EQ(figure(runFigures(run.result, open), "states").body.find("desired"), std::string::npos);
  const std::string& hyd = figure(figures, "hydraulics").body;
  EXPECT_NE(hyd.find("set xlabel 'time t (s)'"), std::string::npos);
  EXPECT_NE(hyd.find("set key outside"), std::string::npos);
}

TEST(sim_run_output, SpeedPerHopHasAPointPerHopAndTheDesiredSpeed) {
  const HopRun& run = hopRun();
  // The figures outlive the reference into them (a temporary vector here
  // left `hops` dangling: a flaky failure under load).
  const std::vector<common::Figure> figures = runFigures(run.result, info());
  const common::Figure& hops = figure(figures, "speed_per_hop");
  int complete = 0;
  for (const auto& h : run.result.summary.hops) complete += std::isfinite(h.forward_speed) ? 1 : 0;
  ASSERT_GE(complete, 1);
  EXPECT_EQ(count(hops.data, "\n"), complete + 1) << hops.data;  // a header line and a row per hop
  EXPECT_NE(hops.body.find("'speed_per_hop.dat' u 1:3"), std::string::npos) << hops.body;
  EXPECT_NE(hops.body.find("0.75 w l"), std::string::npos) << hops.body;
  EXPECT_NE(hops.body.find("set xlabel 'hop'"), std::string::npos);
  EXPECT_NE(hops.body.find("set ylabel 'forward speed (m/s)'"), std::string::npos);
  // A run without a complete hop has no such figure.
  RunResult none;
  none.samples = run.result.samples;
  bool any = false;
  for (const auto& f : runFigures(none, info())) any = any || f.stem == "speed_per_hop";
  EXPECT_FALSE(any);
}

TEST(sim_run_output, PhasePortraitIsPitchRateAgainstPitch) {
  const std::vector<common::Figure> figures = runFigures(hopRun().result, info());
  const common::Figure& pp = figure(figures, "phase_portrait");
  EXPECT_NE(pp.body.find("set xlabel 'body pitch φ (deg)'"), std::string::npos) << pp.body;
  EXPECT_NE(pp.body.find("set ylabel 'pitch rate φ̇ (deg/s)'"), std::string::npos) << pp.body;
  EXPECT_NE(pp.body.find("(d('phi')):"), std::string::npos);
  EXPECT_NE(pp.body.find("t 'stance'"), std::string::npos);
  EXPECT_NE(pp.body.find("t 'flight'"), std::string::npos);
  // Start and end marked from the figure's own data, in degrees.
  const Sample& first = hopRun().result.samples.front();
  std::ostringstream start;
  start.precision(10);
  start << first.q.phi * 180 / M_PI << "," << first.u.phid * 180 / M_PI << "\n";
  EXPECT_NE(pp.data.find("\n" + start.str()), std::string::npos) << pp.data;
  EXPECT_NE(pp.body.find("t 'start'"), std::string::npos);
  EXPECT_NE(pp.body.find("t 'end'"), std::string::npos);
}

/// The first point (the hip) of each block of index `index` in a .dat.
std::vector<std::pair<double, double>> firstPoints(const std::string& dat, int index) {
  std::istringstream in(dat);
  std::string line;
  int blanks = 0, current = 0;
  bool block_start = true;
  std::vector<std::pair<double, double>> out;
  while (std::getline(in, line)) {
    if (line.empty()) {
      ++blanks;
      continue;
    }
    if (blanks >= 2) ++current;
    if (blanks >= 1) block_start = true;
    blanks = 0;
    if (line[0] == '#') continue;
    if (current == index && block_start) {
      std::istringstream row(line);
      double x, z;
      row >> x >> z;
      out.push_back({x, z});
    }
    block_start = false;
  }
  return out;
}

// The complaint: each panel re-centred on the robot, so it never moved
// forward. Now one world frame: each leg starts at the sample's hip x.
TEST(sim_run_output, StickFiguresAreDrawnInOneWorldFrame) {
  const HopRun& run = hopRun();
  const std::vector<double> times = {0.6, 0.9, 1.2, 1.5};
  const common::Figure fig = stickFigure(run.model, run.result.samples, times, "probe");
  EXPECT_EQ(fig.stem, "stick_figures");
  const auto hips = firstPoints(fig.data, 1);  // index 1: the legs, hip first
  ASSERT_EQ(hips.size(), times.size()) << fig.data;
  for (std::size_t k = 1; k < hips.size(); ++k)
    EXPECT_GT(hips[k].first, hips[k - 1].first + 0.05) << "snapshot " << k << " did not advance";
  // Where the robot is, not re-centred: the hip is the sample's q.x.
  const Sample& last = run.result.samples.back();
  EXPECT_NEAR(hips.back().first, last.q.x, 1e-5);
  EXPECT_NEAR(hips.back().second, last.q.z, 1e-5);
  // Travelling further than half its width: one world-frame panel, ground
  // drawn, and a key naming the marks.
  EXPECT_EQ(fig.body.find("multiplot"), std::string::npos);
  EXPECT_NE(fig.body.find("set size ratio -1"), std::string::npos);
  for (const char* mark : {"t 'ground z = 0'", "t 'body'", "t 'leg (dots: hip, knee, ankle, toe, heel)'",
                           "t 'leg spring'"})
    EXPECT_NE(fig.body.find(mark), std::string::npos) << mark;
  EXPECT_EQ(fig.body.find("notitle, "), std::string::npos) << "an unexplained mark: " << fig.body;
  EXPECT_THROW(stickFigure(run.model, {}, times, "x"), std::invalid_argument);
}

// Snapshots close in time (the robot nearly in place, as in a stance
// experiment) get a panel each, but every panel has the same world axes:
// the x range is set once, before the panels, and never re-centred.
TEST(sim_run_output, StickFiguresInPlaceGetPanelsThatShareTheWorldAxes) {
  const HopRun& run = hopRun();
  const common::Figure fig =
      stickFigure(run.model, run.result.samples, {0.60, 0.62, 0.64}, "probe");
  EXPECT_NE(fig.body.find("set multiplot layout 1,3"), std::string::npos) << fig.body;
  EXPECT_EQ(count(fig.body, "set xrange"), 1) << fig.body;
  EXPECT_LT(fig.body.find("set xrange"), fig.body.find("set multiplot"));
  for (int i = 0; i < 3; ++i)
    EXPECT_NE(fig.body.find("index 1 every :::" + std::to_string(i) + "::" + std::to_string(i)),
              std::string::npos)
        << i;
  EXPECT_NE(fig.body.find("set title 't = 0.62 s'"), std::string::npos) << fig.body;
  const auto hips = firstPoints(fig.data, 1);
  ASSERT_EQ(hips.size(), 3u);
  for (const auto& h : hips) EXPECT_GT(h.first, 0.1) << "re-centred on the hip";
}

// End to end with gnuplot: every run figure and the stick figures write
// .png, .svg and .gp (and their own .dat), and removeRunPlots removes them.
TEST(sim_run_output, WritesEveryFigureAsPngAndSvgAndRemovesThem) {
  if (!common::programOnPath("gnuplot")) GTEST_SKIP() << "gnuplot is not installed";
  const HopRun& run = hopRun();
  const std::string dir = test::tempPath("figures");
  fs::remove_all(dir);
  writeRunOutputs(dir, run.result);
  std::string err;
  ASSERT_TRUE(writeRunPlots(dir, run.result, info(), &err)) << err;
  ASSERT_TRUE(writeStickFigures(dir, run.model, run.result.samples, {0.6, 1.2}, "probe", &err))
      << err;
  std::vector<std::string> stems = runFigureStems();
  stems.push_back("stick_figures");
  for (const std::string& stem : stems) {
    for (const char* ext : {".png", ".svg", ".gp"}) {
      EXPECT_TRUE(fs::exists(dir + "/" + stem + ext)) << stem << ext;
      EXPECT_GT(fs::file_size(dir + "/" + stem + ext), 0u) << stem << ext;
    }
    EXPECT_FALSE(fs::exists(dir + "/" + stem + ".gp.log")) << stem;
  }
  for (const char* stem : {"speed_per_hop", "phase_portrait", "stick_figures"})
    EXPECT_TRUE(fs::exists(dir + "/" + std::string(stem) + ".dat")) << stem;
  removeRunPlots(dir);
  for (const std::string& stem : stems)
    for (const char* ext : {".png", ".svg", ".gp", ".dat"})
      EXPECT_FALSE(fs::exists(dir + "/" + stem + ext)) << stem << ext;
  EXPECT_TRUE(fs::exists(dir + "/timeseries.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hoptune::sim
