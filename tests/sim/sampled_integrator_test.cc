#include "sim/sampled_integrator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hoptune::sim {
namespace {

/// A mass on a vertical slider with optional linear spring to the origin
/// and uniform gravity: closed-form motion for every test below.
struct SliderRig {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody::Slider body;

  SliderRig(double mass, double stiffness, double gravity) {
    body = SimTK::MobilizedBody::Slider(
        matter.Ground(), SimTK::Transform(),
        SimTK::Body::Rigid(SimTK::MassProperties(mass, SimTK::Vec3(0), SimTK::Inertia(1e-3))),
        SimTK::Transform());
    if (stiffness > 0)
      SimTK::Force::MobilityLinearSpring(forces, body, SimTK::MobilizerQIndex(0), stiffness, 0.0);
    if (gravity != 0) SimTK::Force::UniformGravity(forces, matter, SimTK::Vec3(-gravity, 0, 0));
    system.realizeTopology();
  }
  SimTK::State start(double x, double v) {
    SimTK::State s = system.getDefaultState();
    body.setOneQ(s, 0, x);
    body.setOneU(s, 0, v);
    return s;
  }
};

TEST(SampledIntegratorTest, OscillatorMatchesClosedFormAtEachAccuracy) {
  // m = 1, k = (2π)²: one period per second, x = cos(2π t).
  const double w = 2 * SimTK::Pi;
  SliderRig rig(1.0, w * w, 0.0);
  double previous = 1.0;
  for (double acc : {1e-3, 1e-5, 1e-8}) {
    SampledIntegrator integ(rig.system, acc, 10.0);  // no sample inside the run
    integ.initialize(rig.start(1.0, 0.0));
    ASSERT_EQ(integ.stepTo(2.0), SampledIntegrator::Status::kReached);
    EXPECT_DOUBLE_EQ(integ.time(), 2.0);
    const double err = std::abs(rig.body.getOneQ(integ.state(), 0) - std::cos(w * 2.0));
    // The global error over two periods stays within a small multiple of
    // the per-step accuracy times the number of periods, and falls with it.
    EXPECT_LT(err, 20 * acc) << "accuracy " << acc;
    EXPECT_LT(err, previous) << "accuracy " << acc;
    previous = err;
  }
  EXPECT_STREQ(SampledIntegrator(rig.system, 1e-4, 0.0005).tableau(), "rkm43");
  EXPECT_STREQ(SampledIntegrator(rig.system, 1e-7, 0.0005).tableau(), "dp54");
}

TEST(SampledIntegratorTest, SamplesEveryGridTimeExactlyOnce) {
  SliderRig rig(1.0, 100.0, 0.0);
  const double period = 0.0005;
  SampledIntegrator integ(rig.system, 1e-4, period);
  std::vector<double> times;
  integ.setSampleHandler([&](SimTK::State& s) {
    times.push_back(s.getTime());
    return true;
  });
  // Start off the grid, as a run restarted from a section point does.
  SimTK::State s = rig.start(0.01, 0.0);
  s.setTime(0.00123);
  integ.initialize(s);
  for (int k = 1; k <= 10; ++k) ASSERT_EQ(integ.stepTo(0.00123 + k * 0.001), SampledIntegrator::Status::kReached);
  // Grid times 0.0015, 0.0020, ..., 0.0110 (≤ 0.01123): 20 samples.
  ASSERT_EQ(times.size(), 20u);
  for (std::size_t i = 0; i < times.size(); ++i)
    EXPECT_DOUBLE_EQ(times[i], (i + 3) * period) << i;
}

TEST(SampledIntegratorTest, HeldInputChangesAtTheSampleOnly) {
  // No forces; the sample handler kicks the mass (a discrete change of u)
  // at each sample. Between samples the motion is uniform, so x(t) is
  // exact: after n kicks of Δv each, v = n Δv.
  SliderRig rig(1.0, 0.0, 0.0);
  SampledIntegrator integ(rig.system, 1e-6, 0.01);
  int kicks = 0;
  integ.setSampleHandler([&](SimTK::State& s) {
    rig.body.setOneU(s, 0, rig.body.getOneU(s, 0) + 0.1);
    ++kicks;
    return true;
  });
  integ.initialize(rig.start(0.0, 0.0));
  ASSERT_EQ(integ.stepTo(0.105), SampledIntegrator::Status::kReached);
  EXPECT_EQ(kicks, 10);
  // x = Σ_{n=1..9} 0.1 n · 0.01 + 1.0 · 0.005.
  double x = 0;
  for (int n = 1; n <= 9; ++n) x += 0.1 * n * 0.01;
  x += 1.0 * 0.005;
  EXPECT_NEAR(rig.body.getOneQ(integ.state(), 0), x, 1e-12);
  EXPECT_NEAR(rig.body.getOneU(integ.state(), 0), 1.0, 1e-12);
}

TEST(SampledIntegratorTest, LocalizesTheApexAndStopsOnIt) {
  // Thrown up at 3 m/s under g: apex at t = v0/g, height v0²/(2g).
  const double g = 9.81, v0 = 3.0;
  SliderRig rig(1.0, 0.0, g);
  SampledIntegrator integ(rig.system, 1e-4, 0.0005);
  int crossings = 0;
  integ.setSection([&](const SimTK::State& s) { return rig.body.getOneU(s, 0); },
                   [&](SimTK::State&) { return ++crossings == 1; });
  integ.initialize(rig.start(0.0, v0));
  EXPECT_EQ(integ.stepTo(1.0), SampledIntegrator::Status::kStopped);
  EXPECT_EQ(crossings, 1);
  EXPECT_NEAR(integ.time(), v0 / g, 1e-10);
  EXPECT_NEAR(rig.body.getOneU(integ.state(), 0), 0.0, 1e-9);
  EXPECT_NEAR(rig.body.getOneQ(integ.state(), 0), v0 * v0 / (2 * g), 1e-9);
}

TEST(SampledIntegratorTest, CountsACrossingOnceAndRearmsOnlyAfterTheWitnessRises) {
  // An oscillator: its velocity falls through zero once per period.
  const double w = 2 * SimTK::Pi;
  SliderRig rig(1.0, w * w, 0.0);
  SampledIntegrator integ(rig.system, 1e-6, 0.0005);
  std::vector<double> at;
  integ.setSection([&](const SimTK::State& s) { return rig.body.getOneU(s, 0); },
                   [&](SimTK::State& s) {
                     at.push_back(s.getTime());
                     return false;
                   });
  // Start at x = 0 moving up at 1 m/s: u = cos(2πt) falls through zero at
  // t = 0.25, 1.25 and 2.25 (and rises through it at 0.75, 1.75).
  integ.initialize(rig.start(0.0, 1.0));
  ASSERT_EQ(integ.stepTo(2.5), SampledIntegrator::Status::kReached);
  ASSERT_EQ(at.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(at[i], 0.25 + i, 1e-6) << i;
}

/// A force that turns NaN after a time: the integrator must report, not throw.
class NanAfter : public SimTK::Force::Custom::Implementation {
 public:
  NanAfter(const SimTK::MobilizedBody& b, double t) : body_(b), t_(t) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility) const override {
    body_.applyOneMobilityForce(s, 0, s.getTime() > t_ ? SimTK::NaN : 0.0, mobility);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  SimTK::MobilizedBody body_;
  double t_;
};

TEST(SampledIntegratorTest, NonFiniteDerivativesEndTheRunWithAReason) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::MobilizedBody::Slider body(matter.Ground(), SimTK::Transform(),
                                    SimTK::Body::Rigid(SimTK::MassProperties(1, SimTK::Vec3(0),
                                                                             SimTK::Inertia(1))),
                                    SimTK::Transform());
  SimTK::Force::Custom(forces, new NanAfter(body, 0.01));
  system.realizeTopology();
  SampledIntegrator integ(system, 1e-4, 0.0005);
  integ.initialize(system.getDefaultState());
  EXPECT_EQ(integ.stepTo(1.0), SampledIntegrator::Status::kFailed);
  EXPECT_NE(integ.failure().find("non-finite"), std::string::npos) << integ.failure();
  EXPECT_LE(integ.time(), 0.0101);
}

TEST(SampledIntegratorTest, RefusesBadSettings) {
  SliderRig rig(1.0, 1.0, 0.0);
  EXPECT_THROW(SampledIntegrator(rig.system, 0.0, 0.0005), std::invalid_argument);
  EXPECT_THROW(SampledIntegrator(rig.system, 0.5, 0.0005), std::invalid_argument);
  EXPECT_THROW(SampledIntegrator(rig.system, 1e-4, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace hoptune::sim
