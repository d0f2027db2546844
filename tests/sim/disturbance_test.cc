// Disturbances (sim/disturbance.h): the push and ground-step grammar, the
// phase detector and push scheduler on made-up sample sequences, and in the
// simulator the analytic effect of a push in ballistic flight (the centre of
// mass's momentum changes by exactly J; a vertical push raises its apex by
// the work the pulse does), pushes fired at their gait phase, a ground step
// under the toe, and determinism.
#include "sim/disturbance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/exact_number.h"
#include "controller/fsm_params.h"
#include "sim/fsm_source.h"
#include "sim/kenken_model.h"
#include "sim/run_output.h"
#include "sim/simulation.h"
#include "test_util.h"

namespace hoptune::sim {
namespace {

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

/// The message of what `f` throws, or "" when it does not throw.
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const DisturbanceError& e) {
    return e.what();
  }
  return "";
}

TEST(DisturbanceTextTest, ParsesTimeAndPhasePushesAndGroundSteps) {
  const Push a = parsePush("t=3.0,jx=8,jz=-1.5,duration=0.02", "--push");
  EXPECT_EQ(a.trigger, PushTrigger::kTime);
  EXPECT_EQ(a.t, 3.0);
  EXPECT_EQ(a.jx, 8.0);
  EXPECT_EQ(a.jz, -1.5);
  EXPECT_EQ(a.duration, 0.02);
  const Push b = parsePush("phase=mid_flight, after=4, n=2, jx=-8", "--push");
  EXPECT_EQ(b.trigger, PushTrigger::kMidFlight);
  EXPECT_EQ(b.after, 4.0);
  EXPECT_EQ(b.occurrence, 2);
  EXPECT_EQ(b.duration, Push{}.duration);
  const GroundStep g = parseGroundStep("x=2.0,dz=0.02", "--ground-step");
  EXPECT_EQ(g.x, 2.0);
  EXPECT_EQ(g.dz, 0.02);
  // "standard" starts from the standard push; fields after it change it.
  const Push s = parsePush("standard,jx=-2.5", "--push");
  const Push std_push = standardPush();
  EXPECT_EQ(s.trigger, std_push.trigger);
  EXPECT_EQ(s.after, std_push.after);
  EXPECT_EQ(s.jx, -2.5);
}

TEST(DisturbanceTextTest, TextRoundTrips) {
  for (const std::string& spec : {"t=0.25,jx=1.5,jz=0,duration=0.005",
                                  "phase=touchdown,n=3,after=1.5,jx=0,jz=2,duration=0.01",
                                  "phase=apex,n=1,after=0,jx=-0.1,jz=0.3,duration=0.0005"}) {
    Disturbance d;
    d.push = parsePush(spec, "--push");
    EXPECT_EQ(disturbanceText(d), "push:" + spec);
  }
  Disturbance g;
  g.kind = Disturbance::Kind::kGroundStep;
  g.ground_step = parseGroundStep("x=-1.25,dz=-0.03", "--ground-step");
  EXPECT_EQ(disturbanceText(g), "ground_step:x=-1.25,dz=-0.03");
}

TEST(DisturbanceTextTest, MalformedSpecsAreRefusedNamingFlagFieldValueAndRange) {
  struct Case {
    std::string spec, must_say;
  };
  const std::vector<Case> pushes = {
      {"t=3,jx=abc", "field 'jx' = 'abc' is not a number (valid range [-20, 20] N s)"},
      {"t=3,jx=25", "field 'jx' = 25 is outside the valid range [-20, 20] N s"},
      {"t=-1,jx=1", "field 't' = -1 is outside the valid range [0, 3600] s"},
      {"t=3,jx=1,duration=0", "field 'duration' = 0 is outside the valid range [0.0005, 0.2] s"},
      {"t=3,jx=.nan", "field 'jx' = '.nan' is not a number"},
      {"t=3,jx=inf", "field 'jx' = 'inf' is not a number"},
      {"t=3,jx=1,force=2", "field 'force' is unknown (valid: phase, n, t, after, jx, jz, duration)"},
      {"t=3,t=4,jx=1", "field 't' is given twice"},
      {"t=3,phase=apex,jx=1", "gives both t (a time trigger) and phase"},
      {"jx=1", "needs t=<time [s]> or phase=<apex, mid_flight, touchdown, mid_stance, lift_off>"},
      {"t=3,after=2,jx=1", "after and n apply to a phase trigger"},
      {"phase=flight,jx=1", "field 'phase' = 'flight' is not a phase (valid: apex, mid_flight"},
      {"phase=apex,n=1.5,jx=1", "field 'n' = 1.5 must be a whole number in [1, 1000]"},
      {"phase=apex,n=0,jx=1", "field 'n' = 0 is outside the valid range [1, 1000]"},
      {"t=3", "fields 'jx' and 'jz' are both 0"},
      {"t=3,jx", "'jx' in \"t=3,jx\" is not key=value"},
  };
  for (const Case& c : pushes) {
    const std::string m = errorOf([&] { parsePush(c.spec, "--push"); });
    EXPECT_TRUE(contains(m, "--push: ")) << c.spec << ": " << m;
    EXPECT_TRUE(contains(m, c.must_say)) << c.spec << ": " << m;
  }
  const std::vector<Case> steps = {
      {"x=2", "field 'dz' is missing (valid range [-0.1, 0.1] m)"},
      {"x=2,dz=0.5", "field 'dz' = 0.5 is outside the valid range [-0.1, 0.1] m"},
      {"standard,x=1,dz=0.01", "'standard' in"},
  };
  for (const Case& c : steps) {
    const std::string m = errorOf([&] { parseGroundStep(c.spec, "--ground-step"); });
    EXPECT_TRUE(contains(m, "--ground-step: ")) << c.spec << ": " << m;
    EXPECT_TRUE(contains(m, c.must_say)) << c.spec << ": " << m;
  }
}

TEST(DisturbanceTextTest, FieldTablesAreSound) {
  EXPECT_TRUE(common::fieldTableProblems(kPushFields, Push{}, common::formatExactG).empty());
  GroundStep g;
  EXPECT_TRUE(common::fieldTableProblems(kGroundStepFields, g, common::formatExactG).empty());
  EXPECT_NO_THROW(validate(standardPush(), "standard push"));
}

TEST(GroundTest, StepsAddUpBeyondTheirEdges) {
  const std::vector<GroundStep> stairs = {{1.0, 0.02}, {2.0, 0.03}, {3.0, -0.01}};
  EXPECT_EQ(groundHeight(stairs, 0.999), 0.0);
  EXPECT_EQ(groundHeight(stairs, 1.0), 0.02);
  EXPECT_DOUBLE_EQ(groundHeight(stairs, 2.5), 0.05);
  EXPECT_DOUBLE_EQ(groundHeight(stairs, 10.0), 0.04);
  EXPECT_EQ(groundHeight({}, 5.0), 0.0);
}

/// A made-up gait at the 0.5 ms sample grid: flight with the centre of mass
/// rising for `up` s then falling, a touchdown with a 2 ms bounce, a stance
/// whose ż_c is negative for `down` s then positive, and so on.
struct SyntheticGait {
  static constexpr double kDt = 0.0005;
  double flight = 0.2, stance = 0.2;
  std::vector<PhaseReading> readings(int hops) const {
    std::vector<PhaseReading> out;
    double t = 0;
    for (int h = 0; h < hops; ++h) {
      for (double s = 0; s < flight - 1e-12; s += kDt, t += kDt)
        out.push_back({t, false, s < flight / 2 ? 1.0 : -1.0, 0});
      for (double s = 0; s < stance - 1e-12; s += kDt, t += kDt) {
        // A bounce: the switch opens for 4 ms, 24 ms after touchdown (as
        // the 0.5 m/s library gait's does).
        const bool bounce = s >= 0.024 - 1e-12 && s < 0.028 - 1e-12;
        out.push_back({t, !bounce, s < stance / 2 ? -1.0 : 1.0, 0});
      }
    }
    return out;
  }
};

TEST(PhaseDetectorTest, FiresEachPhaseOncePerHopAtItsSampleAndIgnoresBounces) {
  const SyntheticGait gait;
  PhaseDetector det;
  std::vector<double> touchdowns, lift_offs, mid_flights, mid_stances;
  for (const PhaseReading& r : gait.readings(3)) {
    const PhaseEvents e = det.update(r);
    if (e.touchdown) touchdowns.push_back(r.t);
    if (e.lift_off) lift_offs.push_back(r.t);
    if (e.mid_flight) mid_flights.push_back(r.t);
    if (e.mid_stance) mid_stances.push_back(r.t);
  }
  const double period = gait.flight + gait.stance;
  ASSERT_EQ(touchdowns.size(), 3u);
  ASSERT_EQ(lift_offs.size(), 2u);  // the run starts in flight and ends in stance
  ASSERT_EQ(mid_flights.size(), 3u);
  ASSERT_EQ(mid_stances.size(), 3u);
  for (int h = 0; h < 3; ++h) {
    // Each at the first sample of its phase (the grid is exact to 1e-9 s).
    EXPECT_NEAR(touchdowns[h], h * period + gait.flight, 1e-9);
    EXPECT_NEAR(mid_flights[h], h * period + gait.flight / 2, 1e-9);
    EXPECT_NEAR(mid_stances[h], h * period + gait.flight + gait.stance / 2, 1e-9);
    // A lift-off once the switch has stayed open for 10 ms.
    if (h > 0) EXPECT_NEAR(lift_offs[h - 1], h * period + kPhaseDebounce, 1e-9);
  }
}

TEST(PhaseDetectorTest, ADropHasNoMidFlightAndApexesComeFromTheWatcher) {
  PhaseDetector det;
  // A drop: ż_c ≤ 0 from the start, so the flight has no top.
  int mids = 0, apexes = 0;
  for (int k = 0; k < 100; ++k) {
    const PhaseEvents e = det.update({k * 0.0005, false, -0.01 * k, k >= 50 ? 1 : 0});
    mids += e.mid_flight;
    apexes += e.apex;
  }
  EXPECT_EQ(mids, 0);
  EXPECT_EQ(apexes, 1);
}

TEST(PushSchedulerTest, PulseIsWholeSamplesOfForceJOverTauAndDeliversJ) {
  const double dt = 0.0005;
  Disturbance d;
  d.push = parsePush("phase=touchdown,n=2,after=0.1,jx=3,jz=-1,duration=0.0102", "test");
  PushScheduler sched({d}, dt);
  const SyntheticGait gait;
  double impulse_x = 0, impulse_z = 0;
  const auto readings = gait.readings(4);
  for (std::size_t k = 0; k < readings.size(); ++k) {
    const SimTK::Vec2 f = sched.update(readings[k]);
    impulse_x += f[0] * dt;  // held until the next sample
    impulse_z += f[1] * dt;
  }
  const AppliedDisturbance& rec = sched.records().at(0);
  ASSERT_TRUE(rec.applied);
  // Touchdowns at 0.2, 0.6, 1.0 s: the second at or after 0.1 s is 0.6 s.
  EXPECT_NEAR(rec.start, 0.6, 1e-9);
  // 10.2 ms rounds to 20 samples (10 ms); the force is J over 10 ms.
  EXPECT_EQ(rec.samples, 20);
  EXPECT_NEAR(rec.end - rec.start, 0.010, 1e-9);
  EXPECT_DOUBLE_EQ(rec.force_x, 3 / 0.010);
  EXPECT_NEAR(rec.jx, 3.0, 1e-9);
  EXPECT_NEAR(rec.jz, -1.0, 1e-9);
  EXPECT_NEAR(impulse_x, 3.0, 1e-9);
  EXPECT_NEAR(impulse_z, -1.0, 1e-9);
  EXPECT_FALSE(sched.pending());
}

/// A model whose run is in ballistic flight throughout: dropped from
/// `toe_height`, valves closed (no source), at accuracy 1e-9 so that the
/// integrator's error is far below the tolerances.
ModelParams flightModel(IntegratorScheme scheme) {
  ModelParams p;
  p.simulation.integrator = scheme;
  p.simulation.accuracy = 1e-9;
  return p;
}

SimTK::Vec3 cmVelocity(const KenkenModel& model, const SimTK::State& s) {
  model.multibodySystem().realize(s, SimTK::Stage::Velocity);
  return model.matter().calcSystemMassCenterVelocityInGround(s);
}

SimTK::Vec3 cmPosition(const KenkenModel& model, const SimTK::State& s) {
  model.multibodySystem().realize(s, SimTK::Stage::Position);
  return model.matter().calcSystemMassCenterLocationInGround(s);
}

class FlightPushTest : public ::testing::TestWithParam<IntegratorScheme> {};

TEST_P(FlightPushTest, ImpulseChangesCentreOfMassMomentumByExactlyJ) {
  // In flight the only external forces are gravity and the push, so
  // m Δv_c = J + m g Δt whatever the valves and joints do (the actuators,
  // spring and stops are internal).
  KenkenModel model(flightModel(GetParam()));
  const double m = model.totalMass();
  const double g = model.params().simulation.gravity;
  RunOptions opt;
  opt.duration = 0.12;
  opt.initial.drop_height = 0.5;  // 0.32 s of free fall before the toe lands
  opt.initial.forward_speed = 0.7;
  Disturbance d;
  d.push = parsePush("t=0.05,jx=2.0,jz=1.5,duration=0.01", "test");
  opt.disturbances = {d};
  const RunResult r = runSimulation(model, nullptr, opt);
  ASSERT_EQ(r.summary.end, EndReason::kCompleted) << r.summary.detail;
  ASSERT_EQ(r.summary.disturbances.size(), 1u);
  const AppliedDisturbance& rec = r.summary.disturbances[0];
  EXPECT_NEAR(rec.start, 0.05, 1e-12);
  EXPECT_NEAR(rec.end, 0.06, 1e-12);
  EXPECT_NEAR(rec.jx, 2.0, 1e-12);
  const SimTK::Vec3 v = cmVelocity(model, r.final_state);
  // Simbody's x–y plane is the paper's x–z. Accuracy 1e-9 over 0.12 s keeps
  // the integration error below 1e-6 m/s.
  EXPECT_NEAR(v[0], 0.7 + 2.0 / m, 1e-6);
  EXPECT_NEAR(v[1], 1.5 / m - g * 0.12, 1e-6);
  // The push's only trace beyond the momentum: no spurious moment about
  // the centre of mass is tested by the unpushed twin below.
}

TEST_P(FlightPushTest, VerticalImpulseRaisesTheApexByTheWorkOfThePulse) {
  // Thrown up at 1 m/s: the centre of mass's apex without a push is
  // z_p + v_p²/2g from the pulse's start (z_p, v_p). A pulse F = J/τ over τ
  // does the work F Δz with Δz = v_p τ + (F/m − g) τ²/2, which raises the
  // apex by F Δz / (m g).
  const ModelParams params = flightModel(GetParam());
  const double t_p = 0.02, jz = 6.0, tau = 0.04;
  auto throwUp = [&](KenkenModel& model) {
    InitialCondition ic;
    ic.drop_height = 0.3;
    SimTK::State s = model.initialState(ic);
    Velocity u;
    u.zd = 1.0;
    model.setVelocity(s, u);
    return s;
  };
  auto apexOf = [&](bool push, SimTK::Vec3* start_z, SimTK::Vec3* start_v) {
    KenkenModel model(params);
    RunOptions opt;
    opt.duration = push ? 0.2 : t_p;
    if (push) {
      Disturbance d;
      d.push.t = t_p;
      d.push.jz = jz;
      d.push.duration = tau;
      opt.disturbances = {d};
    }
    const RunResult r = runSimulationFrom(model, nullptr, throwUp(model), opt);
    EXPECT_EQ(r.summary.end, EndReason::kCompleted) << r.summary.detail;
    if (!push) {
      *start_z = cmPosition(model, r.final_state);
      *start_v = cmVelocity(model, r.final_state);
      return 0.0;
    }
    double top = -1e9;
    for (const Sample& s : r.samples) top = std::max(top, s.cm_z);
    return top;
  };
  SimTK::Vec3 z_p, v_p;
  apexOf(false, &z_p, &v_p);
  const double apex = apexOf(true, nullptr, nullptr);
  KenkenModel model(params);
  const double m = model.totalMass(), g = params.simulation.gravity;
  const double f = jz / tau;
  const double dz = v_p[1] * tau + 0.5 * (f / m - g) * tau * tau;
  const double expected = z_p[1] + v_p[1] * v_p[1] / (2 * g) + f * dz / (m * g);
  // The apex is read off the 1 ms output grid: at most g (0.5 ms)²/2 ≈
  // 1.2e-6 m low.
  EXPECT_NEAR(apex, expected, 3e-6);
  EXPECT_GT(f * dz / (m * g), 0.01);  // the raise being checked is about 2 cm
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, FlightPushTest,
                         ::testing::Values(IntegratorScheme::kSampled, IntegratorScheme::kRkm));

/// The committed 0.5 m/s gait of the period-one library (it hops 20 s and
/// returns from ±0.1 m/s offsets, issue 17).
controller::FsmParams libraryGait(double speed) {
  controller::FsmParams p = controller::readFsmParams(
      test::sourceDir() + "/results/gait_library_period_one/v_0.50/best_params.yaml");
  p.xdot_d = speed;
  return p;
}

/// A closed-loop run of the library gait at 0.5 m/s with `disturbances`.
RunResult hop(const std::vector<Disturbance>& disturbances, double duration = 3.0) {
  KenkenModel model{ModelParams{}};
  FsmSource source(libraryGait(0.5));
  RunOptions opt;
  opt.duration = duration;
  opt.disturbances = disturbances;
  return runSimulation(model, &source, opt);
}

TEST(PhasePushTest, MidFlightPushStartsAtTheTopOfTheCentreOfMassArc) {
  // The pushed run equals the unpushed one up to the push's start, so the
  // unpushed run's samples show where the centre of mass's arc peaked.
  Disturbance d;
  d.push = parsePush("phase=mid_flight,after=1.5,jx=0.5", "test");
  const RunResult pushed = hop({d});
  const RunResult plain = hop({});
  ASSERT_FALSE(plain.summary.fell()) << plain.summary.detail;
  const AppliedDisturbance& rec = pushed.summary.disturbances.at(0);
  ASSERT_TRUE(rec.applied);
  EXPECT_GE(rec.start, 1.5);
  // The flight it fell in, from the hops of the unpushed run.
  const HopRecord* flight = nullptr;
  for (const HopRecord& h : plain.summary.hops)
    if (h.lift_off <= rec.start && rec.start <= h.next_touchdown) flight = &h;
  ASSERT_NE(flight, nullptr) << "push at " << rec.start << " s is not in a flight";
  // The time of the centre of mass's highest sample between two times.
  auto topOf = [&](double from, double to) {
    double top = -1e9, t_top = 0;
    for (const Sample& s : plain.samples)
      if (s.t >= from && s.t <= to && s.cm_z > top) {
        top = s.cm_z;
        t_top = s.t;
      }
    return t_top;
  };
  // The first sample after ż_c falls through zero: within one sample (0.5
  // ms) of the peak, read off the 1 ms output grid (±0.5 ms).
  EXPECT_NEAR(rec.start, topOf(flight->lift_off, flight->next_touchdown), 0.0010 + 1e-9);
  // It is the first flight whose top lies at or after 1.5 s: the flight
  // before (ending at this hop's touchdown) peaked before 1.5 s.
  EXPECT_LT(topOf(flight->touchdown - 0.6, flight->touchdown), 1.5);
}

TEST(PhasePushTest, TouchdownPushStartsAtTheNthTouchdown) {
  Disturbance d;
  d.push = parsePush("phase=touchdown,n=3,after=1.0,jz=-0.5", "test");
  const RunResult pushed = hop({d});
  const RunResult plain = hop({});
  const AppliedDisturbance& rec = pushed.summary.disturbances.at(0);
  ASSERT_TRUE(rec.applied);
  std::vector<double> touchdowns;
  for (const HopRecord& h : plain.summary.hops)
    if (h.touchdown >= 1.0) touchdowns.push_back(h.touchdown);
  ASSERT_GE(touchdowns.size(), 3u);
  // The hop detector dates a touchdown at its first 1 ms output sample; the
  // push at the first 0.5 ms controller sample with the switch closed.
  EXPECT_LE(rec.start, touchdowns[2] + 1e-9);
  EXPECT_GT(rec.start, touchdowns[2] - 0.001 - 1e-9);
}

TEST(PhasePushTest, ApexPushStartsAtTheSampleAfterTheNthLocalizedApex) {
  Disturbance d;
  d.push = parsePush("phase=apex,n=2,after=1.0,jz=0.5", "test");
  const RunResult r = hop({d}, 2.5);
  const AppliedDisturbance& rec = r.summary.disturbances.at(0);
  ASSERT_TRUE(rec.applied);
  // The run is the unpushed one up to the push, so its apexes before it are
  // the gait's. The second apex after 1 s (none lies within a sample of it).
  std::vector<double> apexes;
  for (double a : r.summary.apex_times)
    if (a >= 1.0) apexes.push_back(a);
  ASSERT_GE(apexes.size(), 2u);
  ASSERT_GT(apexes[0], 1.0005);
  // The first 0.5 ms controller sample at or after that apex.
  EXPECT_GE(rec.start, apexes[1] - 1e-12);
  EXPECT_LE(rec.start, apexes[1] + 0.0005 + 1e-9);
}

TEST(PhasePushTest, SameDisturbedRunTwiceGivesIdenticalNumbers) {
  Disturbance p, g;
  p.push = parsePush("phase=mid_stance,after=1,jx=-1,jz=0.5", "test");
  g.kind = Disturbance::Kind::kGroundStep;
  g.ground_step = parseGroundStep("x=0.8,dz=0.01", "test");
  const RunResult a = hop({p, g}, 2.5);
  const RunResult b = hop({p, g}, 2.5);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  EXPECT_EQ(a.summary.steps, b.summary.steps);
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    ASSERT_EQ(a.samples[k].q.x, b.samples[k].q.x) << k;
    ASSERT_EQ(a.samples[k].u.zd, b.samples[k].u.zd) << k;
  }
  EXPECT_EQ(summaryJson(a.summary)["disturbances"], summaryJson(b.summary)["disturbances"]);
  // And the push did something: the run differs from an undisturbed one.
  const RunResult c = hop({}, 2.5);
  EXPECT_NE(a.samples.back().q.x, c.samples.back().q.x);
}

TEST(PhasePushTest, SummaryRecordsTheDeliveredImpulse) {
  Disturbance d;
  d.push = parsePush("t=1.0,jx=1.2,duration=0.0075", "test");
  const RunResult r = hop({d}, 1.2);
  const nlohmann::json j = summaryJson(r.summary);
  ASSERT_TRUE(j.contains("disturbances"));
  const nlohmann::json& e = j["disturbances"][0];
  EXPECT_EQ(e["disturbance"], "push:t=1,jx=1.2,jz=0,duration=0.0075");
  EXPECT_EQ(e["applied"], true);
  EXPECT_NEAR(e["start"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(e["samples"], 15);
  EXPECT_NEAR(e["impulse_x"].get<double>(), 1.2, 1e-12);
  // A run without disturbances has no such key (its summary is unchanged).
  const RunResult plain = hop({}, 0.2);
  EXPECT_FALSE(summaryJson(plain.summary).contains("disturbances"));
  // The states plot marks the push's start with a line; the plain run's has none.
  const std::vector<common::Figure> figs = runFigures(r, RunPlotInfo{});
  ASSERT_FALSE(figs.empty());
  EXPECT_TRUE(contains(figs[0].body, "set arrow 1 from 1, graph 0 to 1, graph 1")) << figs[0].body;
  EXPECT_TRUE(contains(figs[0].body, "push (start)"));
  EXPECT_FALSE(contains(runFigures(plain, RunPlotInfo{})[0].body, "set arrow"));
}

TEST(GroundStepTest, ContactHeightChangesAtTheEdge) {
  KenkenModel model{ModelParams{}};
  const double h = 0.005, dz = 0.02, edge = 1.0;
  InitialCondition ic;
  ic.drop_height = h;  // the toe 5 mm above z = 0
  SimTK::State s = model.initialState(ic);
  Configuration q = model.configuration(s);
  auto toeAt = [&](double x) {
    model.multibodySystem().realize(s, SimTK::Stage::Velocity);
    const double toe_x = model.contact().evaluate(s).p_WT[0];
    q.x += x - toe_x;
    model.setConfiguration(s, q);
    model.multibodySystem().realize(s, SimTK::Stage::Velocity);
    return model.contact().evaluate(s);
  };
  model.contact().setGround({{edge, dz}});
  const ContactSample before = toeAt(edge - 1e-4);
  EXPECT_NEAR(before.penetration, -h, 1e-12);
  EXPECT_EQ(before.normal, 0.0);
  const ContactSample beyond = toeAt(edge + 1e-4);
  EXPECT_NEAR(beyond.penetration, dz - h, 1e-12);
  const auto& c = model.params().contact;
  EXPECT_NEAR(beyond.normal, c.stiffness * std::pow(dz - h, 1.5), 1e-9 * c.stiffness);
  EXPECT_TRUE(model.contact().footSwitch(s));
  // A step down by more than the toe's height leaves it in the air.
  model.contact().setGround({{edge, -dz}});
  EXPECT_NEAR(toeAt(edge + 1e-4).penetration, -dz - h, 1e-12);
  model.contact().setGround({});
}

TEST(GroundStepTest, RunSetsItsGroundAndAHopperLandsOnTheStep) {
  // A drop at 0.5 m/s onto a 1 cm curb 0.3 m ahead: the run's contact uses
  // the step, and the next run on the same model is on flat ground again.
  Disturbance g;
  g.kind = Disturbance::Kind::kGroundStep;
  g.ground_step = parseGroundStep("x=0.3,dz=0.01", "test");
  KenkenModel model{ModelParams{}};
  FsmSource source(libraryGait(0.5));
  RunOptions opt;
  opt.duration = 2.0;
  opt.disturbances = {g};
  const RunResult r = runSimulation(model, &source, opt);
  ASSERT_FALSE(r.summary.fell()) << r.summary.detail;
  // In stance beyond the edge the toe rests about 1 cm higher than before it.
  double before = 1, beyond = -1;
  for (const Sample& s : r.samples)
    if (s.foot_switch && s.grf_z > 50) {
      if (s.toe_x < 0.3 - 0.05) before = std::min(before, s.toe_z);
      if (s.toe_x > 0.3 + 0.05) beyond = std::max(beyond, s.toe_z);
    }
  ASSERT_LT(before, 0.0) << "no stance before the edge";
  EXPECT_GT(beyond, 0.005) << "the toe never stood on the step";
  EXPECT_LT(beyond, 0.0101);
  ASSERT_EQ(r.summary.disturbances.size(), 1u);
  EXPECT_TRUE(r.summary.disturbances[0].applied);
  opt.disturbances.clear();
  runSimulation(model, &source, opt);
  EXPECT_TRUE(model.contact().ground().empty());
}

}  // namespace
}  // namespace hoptune::sim
