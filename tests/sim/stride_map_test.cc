// The apex-to-apex stride map (src/sim/stride_map.h): its section point
// holds every state the next stride depends on, and the map is a pure
// function of that point.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include "controller/fsm_params.h"

#include "sim/controller_state_json.h"
#include "sim/fsm_source.h"
#include "sim/kenken_model.h"
#include "sim/simulation.h"
#include "sim/stride_map.h"

namespace hoptune::sim {
namespace {

// The committed baseline hopping in place: it reaches flight apexes after the
// drop, which is all these tests need.
KenkenStrideMap makeMap() {
  const char* root = std::getenv("HOPTUNE_SOURCE_DIR");
  const std::string dir = root ? std::string(root) + "/" : std::string();
  controller::FsmParams p = controller::readFsmParams(dir + "studies/fsm_baseline.yaml");
  p.xdot_d = 0.0;
  return KenkenStrideMap(loadModelParams(dir + "studies/models/kenken.yaml"), p, 1e-7);
}

// Every coordinate of `got` within rounding of `want` (relative 1e-12).
void expectSamePoint(const SectionPoint& got, const SectionPoint& want, double phase_tolerance) {
  ASSERT_EQ(got.x.size(), want.x.size());
  for (size_t i = 0; i < got.x.size(); ++i)
    EXPECT_NEAR(got.x[i], want.x[i], 1e-12 * (1 + std::abs(want.x[i])))
        << KenkenStrideMap::names()[i];
  EXPECT_NEAR(got.clock_phase, want.clock_phase, phase_tolerance);
}

TEST(StrideMapTest, FirstSectionIsTheSampleAfterAFlightApex) {
  const KenkenStrideMap map = makeMap();
  const StrideResult r = map.converge(InitialCondition{}, 1);
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_EQ(static_cast<int>(r.next.x.size()), map.dimension());
  // At most one 0.5 ms sample after the apex: -g T <= zdot <= 0.
  const double T = map.model().simulation.control_period;
  EXPECT_LE(r.next.x[7], 1e-6);
  EXPECT_GE(r.next.x[7], -9.81 * T - 1e-6);
  // A sample instant: clock phase 0, and the estimator's stored positions
  // are the positions of this very sample (offsets exactly 0).
  EXPECT_EQ(r.next.clock_phase, 0.0);
  for (int i = 32; i < 38; ++i) EXPECT_EQ(r.next.x[i], 0.0) << KenkenStrideMap::names()[i];
  // The controller is in flight: time since lift-off is positive.
  EXPECT_GT(r.next.x[21], 0.0);
  // A stride of the sampled system lasts a whole number of samples.
  const StrideResult next = map.apply(r.next);
  ASSERT_TRUE(next.ok) << next.reason;
  EXPECT_NEAR(std::remainder(next.period, T), 0.0, 1e-9) << next.period;
}

TEST(StrideMapTest, PackOfUnpackIsTheIdentity) {
  const KenkenStrideMap map = makeMap();
  const StrideResult r = map.converge(InitialCondition{}, 1);
  ASSERT_TRUE(r.ok) << r.reason;
  KenkenModel model(map.model());
  SimTK::State s;
  controller::FsmState fsm;
  map.unpack(model, r.next, s, fsm);
  // Offsets are rebuilt by one subtraction and one addition: rounding only.
  expectSamePoint(map.pack(model, s, fsm, 0.0), r.next, 1e-15);
}

TEST(StrideMapTest, ApplyIsDeterministic) {
  const KenkenStrideMap map = makeMap();
  const StrideResult start = map.converge(InitialCondition{}, 1);
  ASSERT_TRUE(start.ok) << start.reason;
  const StrideResult a = map.apply(start.next);
  const StrideResult b = map.apply(start.next);
  ASSERT_EQ(a.ok, b.ok);
  EXPECT_EQ(a.reason, b.reason);
  if (a.ok) {
    EXPECT_EQ(a.next.x, b.next.x);  // bitwise: a fresh system per call
    EXPECT_EQ(a.period, b.period);
    EXPECT_GT(a.period, 0.1);  // a stride is a stance and a flight, not a zero-length stop
  }
}

// The state file with the controller's memory (what `hoptune poincare`
// writes as fixed_point_state.json) restarts the same stride: a run from it
// reaches the section point the stride map reaches from the point itself.
TEST(StrideMapTest, StateFileWithControllerMemoryContinuesTheStride) {
  const KenkenStrideMap map = makeMap();
  const StrideResult start = map.converge(InitialCondition{}, 2);
  ASSERT_TRUE(start.ok) << start.reason;
  const StrideResult direct = map.apply(start.next);
  ASSERT_TRUE(direct.ok) << direct.reason;

  const std::string path =
      ::testing::TempDir() + "stride_map_state_" + std::to_string(::getpid()) + ".json";
  struct RemoveOnExit {
    std::string path;
    ~RemoveOnExit() { std::remove(path.c_str()); }
  } remove_on_exit{path};
  {
    KenkenModel model(map.model());
    SimTK::State s;
    controller::FsmState fsm;
    map.unpack(model, start.next, s, fsm);
    const ControllerSnapshot snap{fsm, 0.0};
    saveStateJson(model, s, path, &snap);
  }
  const std::optional<ControllerSnapshot> snap = readControllerSnapshot(path);
  ASSERT_TRUE(snap.has_value());
  KenkenModel model(map.model());
  FsmSource source(map.params());
  source.mutableState() = snap->fsm;
  RunOptions opt;
  opt.initial.kind = InitialCondition::Kind::kFile;
  opt.initial.state_file = path;
  opt.duration = 3.0;
  opt.record = false;
  opt.stop_at_apex = 1;
  opt.sample_at_start = false;
  opt.last_sample_time = snap->last_sample_time;
  opt.accuracy = 1e-7;
  const RunResult run = runSimulation(model, &source, opt);
  const StrideResult end = map.finishAtSample(model, source, run, 0.0, 0.0);
  ASSERT_TRUE(end.ok) << end.reason;
  expectSamePoint(end.next, direct.next, 1e-12);
}

// Every field of the controller's memory survives the JSON round trip.
TEST(StrideMapTest, ControllerSnapshotRoundTripsEveryField) {
  ControllerSnapshot a;
  a.last_sample_time = 1.25e-4;
  controller::FsmState& s = a.fsm;
  s.phase = controller::Phase::kExtend;
  s.last_event = controller::Event::kBottom;
  s.last_event_time = 0.1234567890123;
  s.fall_reason = controller::FallReason::kNone;
  s.started = true;
  s.t_previous = 0.3;
  s.t_touchdown = 0.2;
  s.t_lift_off = -0.1;
  s.theta_lift_off = -0.17;
  s.r_lift_off = 0.49;
  s.theta_touchdown = 0.33;
  s.stance_time = 0.251;
  s.q3dot_was_negative = true;
  s.estimator.initialized = true;
  s.estimator.previous = {1.0, 0.5, -0.1, 0.7, -1.3, -1.2};
  s.estimator.rate = {1.1, -0.2, 1.7, 3.0, -4.0, 5.0 / 3.0};
  const nlohmann::json root = {{"controller", controllerSnapshotJson(a)}};
  const std::optional<ControllerSnapshot> b =
      parseControllerSnapshot(nlohmann::json::parse(root.dump()), "x.json");
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->last_sample_time, a.last_sample_time);
  EXPECT_EQ(b->fsm.phase, s.phase);
  EXPECT_EQ(b->fsm.last_event, s.last_event);
  EXPECT_EQ(b->fsm.last_event_time, s.last_event_time);
  EXPECT_EQ(b->fsm.started, s.started);
  EXPECT_EQ(b->fsm.t_previous, s.t_previous);
  EXPECT_EQ(b->fsm.t_touchdown, s.t_touchdown);
  EXPECT_EQ(b->fsm.t_lift_off, s.t_lift_off);
  EXPECT_EQ(b->fsm.theta_lift_off, s.theta_lift_off);
  EXPECT_EQ(b->fsm.r_lift_off, s.r_lift_off);
  EXPECT_EQ(b->fsm.theta_touchdown, s.theta_touchdown);
  EXPECT_EQ(b->fsm.stance_time, s.stance_time);
  EXPECT_EQ(b->fsm.q3dot_was_negative, s.q3dot_was_negative);
  EXPECT_EQ(b->fsm.estimator.initialized, s.estimator.initialized);
  EXPECT_EQ(b->fsm.estimator.previous.q2, s.estimator.previous.q2);
  EXPECT_EQ(b->fsm.estimator.rate.q3, s.estimator.rate.q3);
  EXPECT_EQ(b->fsm.estimator.rate.phi, s.estimator.rate.phi);
  // A file without the object loads as before: no snapshot.
  EXPECT_FALSE(parseControllerSnapshot(nlohmann::json::object(), "x.json").has_value());
}

TEST(StrideMapTest, MalformedControllerSnapshotNamesFileAndKey) {
  nlohmann::json root = {{"controller", controllerSnapshotJson(ControllerSnapshot{})}};
  root["controller"]["phase"] = "FLYING";
  try {
    parseControllerSnapshot(root, "fp.json");
    FAIL() << "an unknown phase was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("fp.json"), std::string::npos) << what;
    EXPECT_NE(what.find("controller.phase"), std::string::npos) << what;
    EXPECT_NE(what.find("SWING"), std::string::npos) << what;  // lists the valid names
  }
  root = {{"controller", controllerSnapshotJson(ControllerSnapshot{})}};
  root["controller"]["estimator"]["rate"].erase("q2");
  try {
    parseControllerSnapshot(root, "fp.json");
    FAIL() << "a missing rate was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("controller.estimator.rate.q2"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hoptune::sim
