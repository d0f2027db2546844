#include "sim/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/input_schedule.h"
#include "sim/kenken_model.h"
#include "test_util.h"

namespace hoptune::sim {
namespace {

/// Returns a NaN hip current from `from` seconds on.
class NanSource : public InputSource {
 public:
  explicit NanSource(double from = 0.0) : from_(from) {}
  controller::CurrentCommand update(const controller::SensorReading& r) override {
    return {r.t >= from_ ? std::numeric_limits<double>::quiet_NaN() : 0.0, 0.0};
  }

 private:
  double from_;
};

/// Throws from `from` seconds on.
class ThrowingSource : public InputSource {
 public:
  explicit ThrowingSource(double from) : from_(from) {}
  controller::CurrentCommand update(const controller::SensorReading& r) override {
    if (r.t >= from_) throw std::runtime_error("valve driver fault");
    return {};
  }

 private:
  double from_;
};

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(SimulationTest, NanCurrentEndsWithControllerError) {
  KenkenModel model{ModelParams{}};
  NanSource source;
  RunOptions opt;
  opt.duration = 0.1;
  RunResult r;
  ASSERT_NO_THROW(r = runSimulation(model, &source, opt));
  EXPECT_EQ(r.summary.end, EndReason::kControllerError);
  EXPECT_TRUE(contains(r.summary.detail, "non-finite")) << r.summary.detail;
  // It stops at the first sample that sees the error, well before the end.
  EXPECT_LT(r.summary.duration_simulated, 0.01);
  for (const Sample& s : r.samples) {
    EXPECT_EQ(s.hip_current, 0.0) << "a NaN command must not reach the valve";
  }
}

TEST(SimulationTest, ThrowingSourceEndsWithControllerError) {
  KenkenModel model{ModelParams{}};
  ThrowingSource source(0.05);
  RunOptions opt;
  opt.duration = 0.2;
  RunResult r;
  ASSERT_NO_THROW(r = runSimulation(model, &source, opt));
  EXPECT_EQ(r.summary.end, EndReason::kControllerError);
  EXPECT_TRUE(contains(r.summary.detail, "valve driver fault")) << r.summary.detail;
  // The 0.05 s sample is on the 0.5 ms grid; the run stops there (to the
  // event handling's time resolution, far below the output interval).
  EXPECT_NEAR(r.summary.duration_simulated, 0.05, 1e-6);
}

TEST(SimulationTest, ModelIsReusableAfterControllerError) {
  // runSimulationFrom resets the sampler "for a fresh run": a second run on
  // the same model must not inherit the first run's controller error.
  KenkenModel model{ModelParams{}};
  NanSource bad;
  RunOptions opt;
  opt.duration = 0.02;
  ASSERT_EQ(runSimulation(model, &bad, opt).summary.end, EndReason::kControllerError);
  const RunResult again = runSimulation(model, nullptr, opt);
  EXPECT_EQ(again.summary.end, EndReason::kCompleted) << again.summary.detail;
  EXPECT_NEAR(again.summary.duration_simulated, opt.duration, 1e-9);
}

/// Standing on the toe with the body pitched 35° nose-up: the CM is far
/// behind the toe, so the closed-valve (stiff) robot topples backwards about
/// its toe.
SimTK::State tippedOver(const KenkenModel& model) {
  Configuration c = model.nominalPose(0.45, 0.0);
  c.phi = 0.6;
  SimTK::State s = model.defaultState();
  model.setConfiguration(s, c);
  c.z += 0.001 - model.sample(s).toe_z;  // toe 1 mm above the ground
  model.setConfiguration(s, c);
  model.multibodySystem().realize(s, SimTK::Stage::Position);
  return s;
}

TEST(SimulationTest, ToppledRobotEndsWithFell) {
  KenkenModel model{ModelParams{}};
  RunOptions opt;
  opt.duration = 2.0;
  const RunResult r = runSimulationFrom(model, nullptr, tippedOver(model), opt);
  EXPECT_EQ(r.summary.end, EndReason::kFell) << r.summary.detail;
  EXPECT_TRUE(r.summary.fell());
  EXPECT_LT(r.summary.duration_simulated, opt.duration);
  EXPECT_TRUE(contains(r.summary.detail, " at t = ")) << r.summary.detail;
  EXPECT_FALSE(r.summary.detail.empty());
  // The reason is one of fallReason()'s, and the last state really is fallen.
  ASSERT_FALSE(r.samples.empty());
  const Sample& last = r.samples.back();
  const auto& sp = model.params().simulation;
  const bool low = last.q.z < sp.fall_hip_height;
  const bool pitched = std::abs(last.q.phi) > sp.fall_pitch;
  const bool touching = contains(r.summary.detail, "hit the ground");
  EXPECT_TRUE(low || pitched || touching) << r.summary.detail;
  // Backwards: the pitch grew nose-up.
  EXPECT_GT(last.q.phi, 0.6);
}

TEST(SimulationTest, SettingsNoIntegratorCanHonourAreRefusedAtOnce) {
  // A start time far out (a damaged state file), a NaN or negative
  // duration and an accuracy out of range each end the run before any
  // step, as an integrator failure with the reason, for both schemes.
  for (IntegratorScheme scheme : {IntegratorScheme::kSampled, IntegratorScheme::kRkm}) {
    ModelParams mp;
    mp.simulation.integrator = scheme;
    KenkenModel model(mp);
    auto run = [&](double t0, double duration, double accuracy) {
      SimTK::State s = model.initialState(InitialCondition{});
      s.setTime(t0);
      RunOptions opt;
      opt.duration = duration;
      opt.accuracy = accuracy;
      return runSimulationFrom(model, nullptr, s, opt).summary;
    };
    for (const RunSummary& r : {run(1e300, 1.0, 0), run(-2e6, 1.0, 0), run(0, std::nan(""), 0),
                                run(0, -1.0, 0), run(0, 1.0, 0.5)}) {
      EXPECT_EQ(r.end, EndReason::kIntegratorFailure) << toString(scheme);
      EXPECT_TRUE(contains(r.detail, "refused before integrating")) << r.detail;
      EXPECT_EQ(r.steps, 0);
    }
    // The bounds themselves are accepted.
    const RunSummary ok = run(1e6 - 0.01, 0.01, 0);
    EXPECT_NE(ok.end, EndReason::kIntegratorFailure) << ok.detail;
  }
}

TEST(SimulationTest, StateJsonRoundTripIsExact) {
  KenkenModel model{ModelParams{}};
  SimTK::State s = model.defaultState();
  // Every saved entry gets a distinct value that needs all 17 digits.
  Configuration c{0.1 / 3, 0.5 + 1e-9, -0.2 / 7, 0.3 / 11, -1.1 / 0.9, -1.3 / 1.1};
  Velocity v{0.7 / 3, -0.4 / 7, 0.9 / 11, -1.7 / 3, 2.3 / 7, -0.3 / 13};
  model.setConfiguration(s, c);
  model.setVelocity(s, v);
  model.hip().setActuatorState(s, ActuatorState{0.31 / 3, -0.2 / 7, 0.61 / 9, 0.37 / 11});
  model.knee().setActuatorState(s, ActuatorState{-0.5 / 3, 0.11 / 7, 0.29 / 9, 0.73 / 11});
  model.hip().setCurrent(s, 0.0071 / 3);
  model.knee().setCurrent(s, -0.0043 / 7);
  s.setTime(0.123456789012345);
  const std::string path = test::tempPath("state.json");
  saveStateJson(model, s, path);

  // Into a fresh state of a second model: nothing carries over but the file.
  KenkenModel other{ModelParams{}};
  SimTK::State t = other.defaultState();
  loadStateJson(other, t, path);
  // The JSON writer emits the shortest round-trip form of each double, so
  // every value must come back bitwise.
  EXPECT_EQ(t.getTime(), s.getTime());
  const Configuration c2 = other.configuration(t);
  const Velocity v2 = other.velocity(t);
  for (auto [a, b] : {std::pair{c.x, c2.x}, {c.z, c2.z}, {c.phi, c2.phi}, {c.q1, c2.q1},
                      {c.q2, c2.q2}, {c.q3, c2.q3}, {v.xd, v2.xd}, {v.zd, v2.zd},
                      {v.phid, v2.phid}, {v.q1d, v2.q1d}, {v.q2d, v2.q2d}, {v.q3d, v2.q3d}})
    EXPECT_EQ(a, b);
  EXPECT_EQ(t.getQ().size(), s.getQ().size());
  for (int i = 0; i < s.getQ().size(); ++i) EXPECT_EQ(t.getQ()[i], s.getQ()[i]) << "q" << i;
  for (int i = 0; i < s.getU().size(); ++i) EXPECT_EQ(t.getU()[i], s.getU()[i]) << "u" << i;
  for (const HydraulicForce* a : {&model.hip(), &model.knee()}) {
    const HydraulicForce& b = a == &model.hip() ? other.hip() : other.knee();
    const ActuatorState x = a->actuatorState(s), y = b.actuatorState(t);
    EXPECT_EQ(x.spool, y.spool);
    EXPECT_EQ(x.spool_rate, y.spool_rate);
    EXPECT_EQ(x.c1, y.c1);
    EXPECT_EQ(x.c2, y.c2);
    EXPECT_EQ(a->current(s), b.current(t));
  }
  // The energy integrals (the other Z entries) restart at zero.
  EXPECT_EQ(other.hip().supplyEnergy(t), 0.0);
  EXPECT_EQ(other.knee().pistonWork(t), 0.0);
}

TEST(SimulationTest, StateJsonErrorsNameFileAndEntry) {
  KenkenModel model{ModelParams{}};
  SimTK::State s = model.defaultState();
  const std::string missing_key = test::writeTemp(
      "state_missing.json",
      R"({"format": "hoptune-state-1", "q": {"phi": 0, "x": 0, "z": 0.5, "q1": 0, "q2": -1, "q3": -1},
          "u": {"phi": 0, "x": 0, "z": 0, "q1": 0, "q2": 0},
          "hip": {"spool": 0, "spool_rate": 0, "p1": 0.4, "p2": 0.6, "current": 0},
          "knee": {"spool": 0, "spool_rate": 0, "p1": 0.4, "p2": 0.6, "current": 0}})");
  try {
    loadStateJson(model, s, missing_key);
    ADD_FAILURE() << "a state without u.q3 was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), missing_key)) << e.what();
    EXPECT_TRUE(contains(e.what(), "u.q3")) << e.what();
  }
  const std::string not_json = test::writeTemp("state_bad.json", "{\"q\": [1, 2");
  try {
    loadStateJson(model, s, not_json);
    ADD_FAILURE() << "broken JSON was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), not_json)) << e.what();
  }
}

/// Everything a Sample holds that a run could get wrong, bitwise.
void expectSameSample(const Sample& a, const Sample& b) {
  const double xa[] = {a.t, a.q.x, a.q.z, a.q.phi, a.q.q1, a.q.q2, a.q.q3, a.u.xd, a.u.zd,
                       a.u.phid, a.u.q1d, a.u.q2d, a.u.q3d, a.grf_x, a.grf_z, a.spring_force,
                       a.hip.P1, a.hip.P2, a.knee.P1, a.knee.P2, a.hip.opening, a.knee.opening,
                       a.hip_current, a.knee_current, a.hip_supply_energy, a.knee_supply_energy,
                       a.hip_work, a.knee_work, a.energy.kinetic, a.energy.potential};
  const double xb[] = {b.t, b.q.x, b.q.z, b.q.phi, b.q.q1, b.q.q2, b.q.q3, b.u.xd, b.u.zd,
                       b.u.phid, b.u.q1d, b.u.q2d, b.u.q3d, b.grf_x, b.grf_z, b.spring_force,
                       b.hip.P1, b.hip.P2, b.knee.P1, b.knee.P2, b.hip.opening, b.knee.opening,
                       b.hip_current, b.knee_current, b.hip_supply_energy, b.knee_supply_energy,
                       b.hip_work, b.knee_work, b.energy.kinetic, b.energy.potential};
  for (size_t i = 0; i < sizeof(xa) / sizeof(xa[0]); ++i)
    ASSERT_EQ(xa[i], xb[i]) << "field " << i << " at t = " << a.t;
  ASSERT_EQ(a.foot_switch, b.foot_switch) << "t = " << a.t;
}

TEST(SimulationTest, IdenticalRunsAreBitwiseIdentical) {
  // A drop with both valves driven by sines: the sampler, the hydraulics
  // and the contact all take part.
  ChannelSchedule hip, knee;
  hip.kind = knee.kind = ChannelSchedule::Kind::kSine;
  hip.amplitude = 0.002;
  hip.frequency = 5.0;
  knee.amplitude = 0.003;
  knee.frequency = 3.0;
  RunOptions opt;
  opt.duration = 0.25;
  opt.stop_on_fall = false;
  OpenLoopSchedule s1(hip, knee), s2(hip, knee);
  KenkenModel m1{ModelParams{}}, m2{ModelParams{}};
  const RunResult a = runSimulation(m1, &s1, opt);
  const RunResult b = runSimulation(m2, &s2, opt);
  ASSERT_EQ(a.summary.end, EndReason::kCompleted) << a.summary.detail;
  ASSERT_EQ(a.samples.size(), b.samples.size());
  EXPECT_EQ(a.summary.steps, b.summary.steps);
  for (size_t k = 0; k < a.samples.size(); ++k) expectSameSample(a.samples[k], b.samples[k]);
  // The same model run again: no state may leak from one run to the next.
  const RunResult c = runSimulation(m1, &s1, opt);
  ASSERT_EQ(a.samples.size(), c.samples.size());
  for (size_t k = 0; k < a.samples.size(); ++k) expectSameSample(a.samples[k], c.samples[k]);
}

TEST(SimulationTest, RecordedPassiveDropHasOrderedHopEvents) {
  // The default passive drop: touchdown at about 0.14 s, one bounce, the
  // second touchdown near 0.7 s. Paper Fig. 5: touchdown, bottom, lift-off,
  // apex, then the next touchdown.
  KenkenModel model{ModelParams{}};
  RunOptions opt;
  opt.duration = 0.75;
  opt.stop_on_fall = false;
  const RunResult r = runSimulation(model, nullptr, opt);
  ASSERT_EQ(r.summary.end, EndReason::kCompleted) << r.summary.detail;
  ASSERT_GE(r.summary.hops.size(), 1u) << "the drop must bounce once";
  const HopRecord& h = r.summary.hops.front();
  EXPECT_LT(h.touchdown, h.bottom);
  EXPECT_LT(h.bottom, h.lift_off);
  EXPECT_LT(h.lift_off, h.apex);
  EXPECT_LT(h.apex, h.next_touchdown);
  // The heights agree with the recorded series at those times.
  auto at = [&](double t) -> const Sample& {
    const double dt = model.params().simulation.output_interval;
    return r.samples.at(static_cast<size_t>(std::lround(t / dt)));
  };
  EXPECT_EQ(at(h.bottom).q.z, h.bottom_height);
  EXPECT_EQ(at(h.apex).q.z, h.apex_height);
  EXPECT_TRUE(at(h.bottom).foot_switch);
  EXPECT_FALSE(at(h.apex).foot_switch);
  // The first touchdown is where the ballistic toe reaches the ground: the
  // toe starts 0.1 m up at rest, t = √(2h/g) = 0.143 s; the foot switch
  // closes within a few ms of contact.
  const double t_contact = std::sqrt(2 * 0.1 / model.params().simulation.gravity);
  EXPECT_NEAR(h.touchdown, t_contact, 0.005);
  // The apex lies below the drop height: energy was lost.
  EXPECT_LT(h.apex_height, r.samples.front().q.z);
}

}  // namespace
}  // namespace hoptune::sim
