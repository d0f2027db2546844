// A speed-scheduled run of the committed gait library
// (results/gait_library_period_one): the parameter set changes only at
// flight apexes, always to the library's set for the profile's speed, and a
// schedule that never changes the set runs bit for bit like the plain FSM.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "controller/gait_schedule.h"
#include "sim/fsm_source.h"
#include "sim/gait_library.h"
#include "sim/simulation.h"
#include "sim/speed_tracking.h"

namespace hoptune::sim {
namespace {

std::string sourcePath(const std::string& relative) {
  const char* root = std::getenv("HOPTUNE_SOURCE_DIR");
  return (root ? std::string(root) + "/" : std::string()) + relative;
}

const char* kLibrary = "results/gait_library_period_one";

controller::GaitSchedule schedule(const std::string& profile, controller::GaitBlend blend) {
  const GaitLibraryFiles lib = loadGaitLibrary(kLibrary, "--library", sourcePath);
  controller::GaitSchedule g;
  g.library = lib.library;
  g.blend = blend;
  g.profile = controller::profileForLibrary(g.library, profile, "--speed-profile",
                                            controller::ProfileShape::kRamp);
  return g;
}

ModelParams model() { return loadModelParams(sourcePath("studies/models/kenken.yaml")); }

bool sameParams(const controller::FsmParams& a, const controller::FsmParams& b) {
  for (const auto& f : controller::kFsmParamFields)
    if (a.*(f.member) != b.*(f.member)) return false;
  return true;
}

// Watches the FSM source from outside: the time and phase of every sample
// after which its parameter set differs from before, independent of the
// source's own switch log.
class ChangeWatcher : public InputSource {
 public:
  explicit ChangeWatcher(FsmSource& fsm) : fsm_(fsm), last_(fsm.params()) {}
  controller::CurrentCommand update(const controller::SensorReading& r) override {
    const controller::Phase before = fsm_.state().phase;
    const controller::CurrentCommand c = fsm_.update(r);
    if (!sameParams(fsm_.params(), last_)) {
      changes.push_back({r.t, before, fsm_.state().phase});
      last_ = fsm_.params();
    }
    return c;
  }
  int phase() const override { return fsm_.phase(); }
  struct Change {
    double t;
    controller::Phase before, after;
  };
  std::vector<Change> changes;

 private:
  FsmSource& fsm_;
  controller::FsmParams last_;
};

TEST(gait_schedule_run, ParametersChangeOnlyAtFlightApexes) {
  // A ramp through three tuned speeds: a new blend at almost every apex.
  const controller::GaitSchedule g = schedule("0:0.5,1:0.5,4:1.5", controller::GaitBlend::kInterpolate);
  KenkenModel kenken(model());
  FsmSource fsm(g);
  ChangeWatcher watcher(fsm);
  RunOptions opt;
  opt.duration = 4.0;
  opt.record = false;
  const RunResult r = runSimulation(kenken, &watcher, opt);
  ASSERT_EQ(r.summary.end, EndReason::kCompleted) << r.summary.detail;
  const std::vector<double>& apexes = r.summary.apex_times;
  ASSERT_GE(apexes.size(), 6u);
  ASSERT_GE(watcher.changes.size(), 5u) << "the ramp must change the set";
  for (const auto& c : watcher.changes) {
    // In flight, before and after the sample.
    EXPECT_EQ(c.before, controller::Phase::kSwing) << "t = " << c.t;
    EXPECT_EQ(c.after, controller::Phase::kSwing) << "t = " << c.t;
    // Just after a localized apex (ż = 0 of the plant): the estimate of ż
    // lags by 1/(2π·50 Hz) = 3.2 ms, plus up to one 0.5 ms sample; 6 ms
    // leaves margin and is far below the ~0.15 s from apex to touchdown.
    double lag = 1e9;
    for (double a : apexes)
      if (a <= c.t) lag = std::min(lag, c.t - a);
    EXPECT_LE(lag, 0.006) << "change at t = " << c.t << " is not just after an apex";
  }
  // No change in a stance, by the hop records too.
  for (const HopRecord& h : r.summary.hops)
    for (const auto& c : watcher.changes)
      EXPECT_FALSE(c.t > h.touchdown && c.t < h.lift_off) << "change at " << c.t << " in stance";
  // The source's log agrees with the watcher, and each set is the library's
  // for the profile's speed at that time.
  const auto& log = fsm.switches();
  ASSERT_FALSE(log.empty());
  EXPECT_TRUE(log.front().initial);
  EXPECT_EQ(log.front().set.desired_speed, 0.5);
  for (size_t i = 1; i < log.size(); ++i) {
    EXPECT_FALSE(log[i].initial);
    const controller::ActiveSet want =
        controller::gaitSetFor(g.library, g.profile.at(log[i].time), g.blend);
    EXPECT_TRUE(sameParams(log[i].set.params, want.params)) << "t = " << log[i].time;
  }
  // One swap per apex after the first rise (apexes after the drop's first
  // touchdown), except where the profile is flat and the set unchanged.
  EXPECT_GE(log.size(), apexes.size() - 1);
  // The last swap's set is the one in use.
  EXPECT_TRUE(sameParams(fsm.params(), log.back().set.params));
}

TEST(gait_schedule_run, AScheduleThatKeepsOneSetRunsBitForBitLikeThePlainController) {
  // A constant profile at a tuned speed: every apex swaps in the same set.
  const controller::GaitSchedule g = schedule("0:1.0", controller::GaitBlend::kInterpolate);
  const controller::FsmParams v1 = g.library.sets[4];
  ASSERT_EQ(v1.xdot_d, 1.0);
  RunOptions opt;
  opt.duration = 2.0;
  opt.record = false;
  KenkenModel a(model()), b(model());
  FsmSource scheduled(g), plain(v1);
  const RunResult ra = runSimulation(a, &scheduled, opt);
  const RunResult rb = runSimulation(b, &plain, opt);
  ASSERT_GE(scheduled.switches().size(), 3u);
  ASSERT_EQ(ra.summary.hops.size(), rb.summary.hops.size());
  ASSERT_GE(ra.summary.hops.size(), 2u);
  for (size_t i = 0; i < ra.summary.hops.size(); ++i)
    EXPECT_EQ(ra.summary.hops[i].forward_speed, rb.summary.hops[i].forward_speed) << i;
  EXPECT_EQ(ra.summary.steps, rb.summary.steps);
  const SimTK::Vector& qa = ra.final_state.getQ();
  const SimTK::Vector& qb = rb.final_state.getQ();
  ASSERT_EQ(qa.size(), qb.size());
  for (int i = 0; i < qa.size(); ++i) EXPECT_EQ(qa[i], qb[i]) << "q[" << i << "]";
}

TEST(gait_schedule_run, TrackingTableFollowsTheHopsAndSegments) {
  const controller::GaitSchedule g = schedule("0:0.5,2:1.0", controller::GaitBlend::kNearest);
  KenkenModel kenken(model());
  FsmSource fsm(g);
  RunOptions opt;
  opt.duration = 3.0;
  opt.record = false;
  const RunResult r = runSimulation(kenken, &fsm, opt);
  const SpeedTracking t = trackSpeed(r.summary, g.profile, fsm.switches());
  ASSERT_EQ(t.segments.size(), 2u);
  EXPECT_EQ(t.segments[0].start, 0.0);
  EXPECT_EQ(t.segments[0].end, 2.0);
  EXPECT_EQ(t.segments[1].end, 3.0);
  EXPECT_EQ(t.segments[0].hops + t.segments[1].hops, static_cast<int>(t.hops.size()));
  for (const TrackedHop& h : t.hops) {
    const double mid = 0.5 * (h.touchdown + h.next_touchdown);
    EXPECT_DOUBLE_EQ(h.desired_speed, mid < 2 ? 0.5 + 0.25 * mid : 1.0);
    // Nearest sets: v_0.50, v_0.75 or v_1.00, with the profile's ẋ_d.
    EXPECT_TRUE(h.set == "v_0.50" || h.set == "v_0.75" || h.set == "v_1.00") << h.set;
    EXPECT_GE(h.commanded_speed, 0.5);
    EXPECT_LE(h.commanded_speed, 1.0);
  }
  // The segment RMS is the RMS of the hops' errors.
  double sum2 = 0;
  int n = 0;
  for (const TrackedHop& h : t.hops)
    if (h.segment == 1) {
      sum2 += std::pow(h.measured_speed - h.desired_speed, 2);
      ++n;
    }
  ASSERT_GT(n, 0);
  EXPECT_DOUBLE_EQ(t.segments[1].rms_error, std::sqrt(sum2 / n));
  EXPECT_EQ(t.fell, r.summary.fell());
  // One CSV row per hop, plus the header.
  const std::string csv = trackingCsv(t);
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')), t.hops.size() + 1);
}

}  // namespace
}  // namespace hoptune::sim
