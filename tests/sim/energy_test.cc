// Energy bookkeeping of the whole model (tests kenken_model.h's EnergyTerms
// and the piston-work integrals of hydraulic_force.h through a run).
//
// The actuators' mobility forces have no potential energy in Simbody, but a
// closed valve makes each chamber a column of compressible oil: the oil
// stores the energy the mechanism does on it. hip_work and knee_work are
// ∫ F ẋ dt, the work the actuators do on the mechanism, so the oil's energy is
// −(hip_work + knee_work) and E_mech − (hip_work + knee_work) is the total
// energy of mechanism plus oil.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/kenken_model.h"
#include "sim/simulation.h"

namespace hoptune::sim {
namespace {

/// The default model with every dissipative element switched off.
ModelParams conservative() {
  ModelParams p;
  p.contact.dissipation = 0;
  p.contact.friction = 0;
  p.leg.stop_damping = 0;
  p.leg.spring_damping = 0;
  p.leg.spring_solid_damping = 0;
  p.hydraulics.coulomb_friction = 0;
  p.hydraulics.viscous_friction = 0;
  p.hydraulics.internal_leakage = 0;
  p.hydraulics.external_leakage = 0;
  return p;
}

double totalEnergy(const Sample& s) { return s.energy.mechanical() - (s.hip_work + s.knee_work); }

/// The default passive drop (toe 0.1 m above the ground, valves closed):
/// the first impact is at about 0.14 s. Over 0.4 s the toe bounces many
/// times on the elastic contact and the undamped robot starts to topple,
/// so stop_on_fall is off.
RunResult passiveDrop(const ModelParams& p, double accuracy) {
  KenkenModel model(p);
  RunOptions opt;
  opt.duration = 0.4;
  opt.stop_on_fall = false;
  opt.accuracy = accuracy;
  return runSimulation(model, nullptr, opt);
}

int touchdowns(const std::vector<Sample>& samples) {
  int n = 0;
  for (size_t k = 1; k < samples.size(); ++k)
    if (samples[k].foot_switch && !samples[k - 1].foot_switch) ++n;
  return n;
}

double maxDrift(const std::vector<Sample>& samples) {
  const double e0 = totalEnergy(samples.front());
  double d = 0;
  for (const Sample& s : samples) d = std::max(d, std::abs(totalEnergy(s) - e0));
  return d;
}

TEST(EnergyTest, ConservedWithoutDissipation) {
  const ModelParams p = conservative();
  const RunResult fine = passiveDrop(p, 1e-6);
  ASSERT_EQ(fine.summary.end, EndReason::kCompleted) << fine.summary.detail;
  ASSERT_GE(touchdowns(fine.samples), 3) << "the test needs several bounces";
  // The oil's share is not negligible: ignoring the piston work would break
  // the balance by this much.
  double max_work = 0;
  for (const Sample& s : fine.samples) max_work = std::max(max_work, std::abs(s.hip_work + s.knee_work));
  EXPECT_GT(max_work, 0.1);  // measured 0.8 J
  // Bound: 2e-4 J, 1.5e-5 of the 13 J the robot falls through (m g h =
  // 13.26 kg × 9.81 × 0.1 m). An error-controlled integrator's energy drift
  // scales with its tolerance; at 1e-6 the drift measured 2e-5 J (1e-5:
  // 3e-4 J, 1e-4: 5e-3 J), so the bound leaves a factor of ten while any
  // missing or mis-signed energy term (oil ~0.8 J, spring, contact, stops)
  // exceeds it by three orders of magnitude.
  EXPECT_LT(maxDrift(fine.samples), 2e-4);
  // And the drift is the integrator's: it shrinks with the tolerance.
  const RunResult coarse = passiveDrop(p, 1e-5);
  ASSERT_EQ(coarse.summary.end, EndReason::kCompleted) << coarse.summary.detail;
  EXPECT_LT(maxDrift(fine.samples), maxDrift(coarse.samples));
}

TEST(EnergyTest, DefaultModelLosesEnergyAtImpact) {
  // With the regularized friction law: the stiction anchor's stored energy
  // is only approximate while the toe slides under a changing normal force
  // (sim/toe_contact.cc; measured here: up to 3 mJ per ms above the
  // balance at lift-off), so it would blur the 2e-4 J bound on every other
  // element. The stiction law has its own tests (toe_contact_test.cc).
  ModelParams p;
  p.contact.friction_model = FrictionModel::kRegularized;
  const RunResult r = passiveDrop(p, 1e-6);
  ASSERT_EQ(r.summary.end, EndReason::kCompleted) << r.summary.detail;
  const double e0 = totalEnergy(r.samples.front());
  // Every remaining non-conservative element (Hunt–Crossley damping,
  // Coulomb friction at the toe, stop and solid-spring damping) can only
  // remove energy; seal friction and leakage act inside the actuator's work
  // and oil. So E_mech − W never rises by more than the integrator's error,
  // bounded as in ConservedWithoutDissipation (2e-4 J over a run, which also
  // bounds any single output interval).
  const Sample* before_contact = nullptr;  // last sample with the toe in the air
  bool touched = false;
  for (size_t k = 1; k < r.samples.size(); ++k) {
    EXPECT_LE(totalEnergy(r.samples[k]), totalEnergy(r.samples[k - 1]) + 2e-4)
        << "energy created at t = " << r.samples[k].t;
    touched = touched || r.samples[k].toe_z <= 0;
    if (!touched) before_contact = &r.samples[k];
  }
  ASSERT_TRUE(touched) << "no impact";
  ASSERT_NE(before_contact, nullptr);
  // Before the impact the robot is in free fall: nothing dissipates.
  EXPECT_NEAR(totalEnergy(*before_contact), e0, 2e-4);
  // After it, energy is strictly lower: by more than 0.1 J (1 % of the
  // impact energy, 500 times the integrator bound). Hunt–Crossley with
  // c = 0.5 s/m has a restitution of about 0.6 at the 1.4 m/s impact, so the
  // toe loses most of its impact energy, and the joint stops and the solid
  // leg spring take their share (measured loss 1.6 J).
  const double e_end = totalEnergy(r.samples.back());
  EXPECT_LT(e_end, e0 - 0.1);
}

}  // namespace
}  // namespace hoptune::sim
