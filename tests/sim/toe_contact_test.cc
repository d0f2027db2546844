#include "sim/toe_contact.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/kenken_model.h"

namespace hoptune::sim {
namespace {

/// A point mass on a vertical slider (Simbody's Y, our z) with the toe
/// contact at its origin, no gravity: an impact on the ground in isolation.
struct DropRig {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody::Slider body;
  const ToeContact* contact = nullptr;

  DropRig(double mass, const ContactParams& cp) {
    // The slider moves along its F frame's x axis; turn that onto ground Y.
    const SimTK::Transform X_GF(SimTK::Rotation(SimTK::Pi / 2, SimTK::ZAxis));
    body = SimTK::MobilizedBody::Slider(
        matter.Ground(), X_GF,
        SimTK::Body::Rigid(SimTK::MassProperties(mass, SimTK::Vec3(0), SimTK::Inertia(1e-3))),
        SimTK::Transform());
    auto* c = new ToeContact(forces, body, SimTK::Vec3(0), cp);
    SimTK::Force::Custom(forces, c);
    contact = c;
    system.realizeTopology();
  }

  /// Rebound speed over impact speed for an impact at `v` [m/s].
  double restitution(double v) {
    SimTK::State s = system.getDefaultState();
    body.setOneQ(s, 0, 1e-6);  // 1 µm above the ground
    body.setOneU(s, 0, -v);
    SimTK::RungeKuttaMersonIntegrator integ(system);
    integ.setAccuracy(1e-8);
    SimTK::TimeStepper ts(system, integ);
    ts.initialize(s);
    // A Hertzian contact lasts about 3.2 (m/k)^(2/5) v^(-1/5): 7–11 ms here.
    // Without gravity the speed is constant once the mass is back above its
    // start, so it can be read at any time after that.
    for (int k = 1; k <= 500 && ts.getState().getQ()[0] <= 1e-6; ++k) ts.stepTo(k * 1e-4);
    EXPECT_GT(ts.getState().getQ()[0], 1e-6) << "no rebound within 50 ms";
    return body.getOneU(ts.getState(), 0) / v;
  }
};

/// The same impact integrated here with RK4 on the 1-D Hunt–Crossley law
/// m δ̈ = −k δ^1.5 (1 + 1.5 c δ̇), the force never pulling.
double restitutionRk4(double mass, const ContactParams& cp, double v) {
  double d = 0, dd = v;  // penetration and its rate
  auto acc = [&](double x, double xd) {
    if (x <= 0) return 0.0;
    return -std::max(0.0, cp.stiffness * x * std::sqrt(x) * (1 + 1.5 * cp.dissipation * xd)) /
           mass;
  };
  const double h = 1e-8;
  for (int i = 0; i < 10000000; ++i) {
    const double k1x = dd, k1v = acc(d, dd);
    const double k2x = dd + h / 2 * k1v, k2v = acc(d + h / 2 * k1x, dd + h / 2 * k1v);
    const double k3x = dd + h / 2 * k2v, k3v = acc(d + h / 2 * k2x, dd + h / 2 * k2v);
    const double k4x = dd + h * k3v, k4v = acc(d + h * k3x, dd + h * k3v);
    d += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    dd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (d < 0) break;
  }
  return -dd / v;
}

TEST(ToeContactTest, ElasticImpactRestitutesFully) {
  ContactParams cp;
  cp.dissipation = 0;
  cp.friction = 0;
  DropRig rig(1.0, cp);
  // Accuracy 1e-8 on an O(1 m/s) speed: 1e-6 is a hundredfold margin.
  EXPECT_NEAR(rig.restitution(1.0), 1.0, 1e-6);
}

TEST(ToeContactTest, HuntCrossleyRestitution) {
  ContactParams cp;
  cp.friction = 0;
  const double mass = 1.0;
  DropRig rig(mass, cp);
  for (double v : {0.1, 0.6, 1.4}) {
    const double e = rig.restitution(v);
    // Against the same law integrated independently: the two integrations
    // agree to their accuracy (1e-6 covers the 1 µm start above ground).
    EXPECT_NEAR(e, restitutionRk4(mass, cp, v), 1e-5) << "v = " << v;
    EXPECT_LT(e, 1.0);
  }
  // Small c·v: Hunt & Crossley's e ≈ 1 − c v for this form of the law
  // (damping 1.5 c k δ^1.5 δ̇; Marhefka & Orin 1999, λ = 3(1 − e)k/(2v)).
  // At c v = 0.05 the first-order formula is good to about 10 % of 1 − e.
  const double v = 0.1;
  EXPECT_NEAR(1.0 - rig.restitution(v), cp.dissipation * v, 0.1 * cp.dissipation * v);
}

TEST(ToeContactTest, NormalForceIsHuntCrossleyAndNeverPulls) {
  ContactParams cp;
  DropRig rig(1.0, cp);
  SimTK::State s = rig.system.getDefaultState();
  const double delta = 1e-3;
  rig.body.setOneQ(s, 0, -delta);
  rig.system.realize(s, SimTK::Stage::Velocity);
  const ContactSample c = rig.contact->evaluate(s);
  EXPECT_NEAR(c.penetration, delta, 1e-15);
  // Hertzian static force: rounding only.
  const double elastic = cp.stiffness * delta * std::sqrt(delta);
  EXPECT_NEAR(c.normal, elastic, 1e-9 * elastic);
  EXPECT_EQ(c.tangential, 0.0);  // no slip
  EXPECT_TRUE(rig.contact->footSwitch(s));
  // Penetrating at 0.2 m/s adds 1.5 c δ̇ of the elastic force.
  rig.body.setOneU(s, 0, -0.2);
  rig.system.realize(s, SimTK::Stage::Velocity);
  EXPECT_NEAR(rig.contact->evaluate(s).normal, elastic * (1 + 1.5 * cp.dissipation * 0.2),
              1e-9 * elastic);
  // Withdrawing faster than 1/(1.5 c) the law would pull: the force is zero.
  rig.body.setOneU(s, 0, 2.0 / (1.5 * cp.dissipation));
  rig.system.realize(s, SimTK::Stage::Velocity);
  EXPECT_EQ(rig.contact->evaluate(s).normal, 0.0);
  EXPECT_FALSE(rig.contact->footSwitch(s));
}

TEST(ToeContactTest, FrictionOpposesSlipAndSaturatesAtMuN) {
  // On the robot: toe 1 mm into the ground, the whole robot sliding at v
  // (no rotation, so the toe slides at v too). F_t = −μ N v / √(v² + v_s²).
  ModelParams mp;
  mp.contact.friction_model = FrictionModel::kRegularized;
  const KenkenModel model{mp};
  const ContactParams& cp = model.params().contact;
  SimTK::State s = model.defaultState();
  model.setConfiguration(s, model.nominalPose(0.45, -1e-3));
  for (double v : {0.5, 0.02, -0.01, 0.0}) {
    Velocity u;
    u.xd = v;
    model.setVelocity(s, u);
    const Sample smp = model.sample(s);
    const double expected =
        -cp.friction * smp.grf_z * v / std::sqrt(v * v + cp.slip_velocity * cp.slip_velocity);
    EXPECT_NEAR(smp.grf_x, expected, 1e-9 * smp.grf_z) << "v = " << v;
    EXPECT_LE(smp.grf_x * v, 0.0);                            // opposes the slip
    EXPECT_LE(std::abs(smp.grf_x), cp.friction * smp.grf_z);  // never beyond μN
  }
}

TEST(ToeContactTest, PotentialEnergyIsIntegralOfElasticForce) {
  // 0.4 k δ^2.5 = ∫ k δ^1.5 dδ: its derivative is the static force.
  ContactParams cp;
  DropRig rig(1.0, cp);
  SimTK::State s = rig.system.getDefaultState();
  auto energy = [&](double delta) {
    rig.body.setOneQ(s, 0, -delta);
    rig.system.realize(s, SimTK::Stage::Dynamics);
    return rig.system.calcPotentialEnergy(s);
  };
  const double delta = 2e-3, h = 1e-7;
  const double force = cp.stiffness * delta * std::sqrt(delta);
  // Central difference, error O(h²) relative ≈ 1e-9; rounding 1e-16 E/h ≈ 1e-8 N.
  EXPECT_NEAR((energy(delta + h) - energy(delta - h)) / (2 * h), force, 1e-6 * force);
  EXPECT_EQ(energy(-1e-3), 0.0);  // no energy in the air
}

/// A block of mass m on an incline of angle α under the stiction law alone,
/// integrated with a fine RK4 along the slope (x down the slope):
/// m ẍ = m g sin α + F(d, ẋ, N), N = m g cos α. Returns (x, ẋ) after `t_end`.
struct InclineResult {
  double x = 0, v = 0, deflection = 0;
};
InclineResult slideOnIncline(const ContactParams& cp, double alpha_deg, double t_end,
                             double v0 = 0.0) {
  const double m = 2.0, g = 9.81, alpha = alpha_deg * SimTK::Pi / 180;
  const double normal = m * g * std::cos(alpha);
  double x = 0, v = v0, d = 0;
  auto deriv = [&](double xv, double dv, double& a, double& dd) {
    (void)xv;
    const StictionForce f = stictionForce(cp, dv, xv, normal);
    a = g * std::sin(alpha) + f.force / m;
    dd = f.deflection_rate;
  };
  const double h = 1e-5;
  for (int i = 0; i < static_cast<int>(t_end / h + 0.5); ++i) {
    double a1, d1, a2, d2, a3, d3, a4, d4;
    deriv(v, d, a1, d1);
    deriv(v + h / 2 * a1, d + h / 2 * d1, a2, d2);
    deriv(v + h / 2 * a2, d + h / 2 * d2, a3, d3);
    deriv(v + h * a3, d + h * d3, a4, d4);
    x += h / 6 * (v + 2 * (v + h / 2 * a1) + 2 * (v + h / 2 * a2) + (v + h * a3));
    v += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    d += h / 6 * (d1 + 2 * d2 + 2 * d3 + d4);
  }
  return {x, v, d};
}

TEST(StictionTest, BlockSticksBelowTheFrictionAngle) {
  ContactParams cp;  // μ = 0.8: friction angle 38.7°
  for (double alpha : {10.0, 30.0}) {
    const InclineResult r = slideOnIncline(cp, alpha, 2.0);
    // Stuck: the block has settled on the anchor spring, at the deflection
    // that carries the slope's pull, m g sin α / k_t (under 0.1 mm here).
    const double hold = 2.0 * 9.81 * std::sin(alpha * SimTK::Pi / 180) / cp.tangential_stiffness;
    EXPECT_NEAR(r.x, hold, 0.02 * hold) << "alpha = " << alpha;
    EXPECT_NEAR(r.v, 0.0, 1e-6) << "alpha = " << alpha;
  }
  // Just below the friction angle, the load applied at once overshoots the
  // static deflection (damping ratio 0.47 on 2 kg: 19 %), which exceeds μN
  // for a moment: the block slips a fraction of a millimetre, then sticks.
  const InclineResult r = slideOnIncline(cp, 38.0, 2.0);
  EXPECT_NEAR(r.v, 0.0, 1e-6);
  EXPECT_LT(r.x, 1e-3);
}

TEST(StictionTest, BlockSlidesAboveTheFrictionAngleWithCoulombAcceleration) {
  ContactParams cp;
  for (double alpha : {40.0, 50.0, 70.0}) {
    // Sliding: a = g (sin α − μ cos α) once the anchor slides. Measure it
    // between 0.5 and 1.5 s, well after the first few ms of loading.
    const InclineResult a = slideOnIncline(cp, alpha, 0.5);
    const InclineResult b = slideOnIncline(cp, alpha, 1.5);
    const double rad = alpha * SimTK::Pi / 180;
    const double expected = 9.81 * (std::sin(rad) - cp.friction * std::cos(rad));
    EXPECT_NEAR((b.v - a.v) / 1.0, expected, 0.005 * expected + 1e-6) << "alpha = " << alpha;
  }
  // A block launched at 2 m/s down a gentle slope decelerates at
  // g (μ cos α − sin α) and then sticks.
  const double rad = 10.0 * SimTK::Pi / 180;
  const double decel = 9.81 * (cp.friction * std::cos(rad) - std::sin(rad));
  const InclineResult r1 = slideOnIncline(cp, 10.0, 0.1, 2.0);
  const InclineResult r2 = slideOnIncline(cp, 10.0, 0.2, 2.0);
  EXPECT_NEAR((r1.v - r2.v) / 0.1, decel, 0.005 * decel);
  const InclineResult stop = slideOnIncline(cp, 10.0, 1.0, 2.0);
  EXPECT_NEAR(stop.v, 0.0, 1e-6);
  // Distance to rest v0² / (2 a), plus the small hold deflection.
  EXPECT_NEAR(stop.x, 4.0 / (2 * decel), 0.01 * 4.0 / (2 * decel));
}

TEST(StictionTest, ForceNeverExceedsMuNAndDeflectionRelaxesWithoutLoad) {
  ContactParams cp;
  for (double d : {-5e-3, -1e-4, 0.0, 2e-4, 4e-3})
    for (double v : {-1.0, -1e-3, 0.0, 0.3})
      for (double n : {0.0, 50.0, 800.0}) {
        const StictionForce f = stictionForce(cp, d, v, n);
        EXPECT_LE(std::abs(f.force), cp.friction * n + 1e-12);
      }
  // No normal force: no force, and ḋ = −d/τ at rest (τ = c_t/k_t).
  const double tau = cp.tangential_damping / cp.tangential_stiffness;
  const StictionForce f = stictionForce(cp, 1e-3, 0.0, 0.0);
  EXPECT_EQ(f.force, 0.0);
  EXPECT_NEAR(f.deflection_rate, -1e-3 / tau, 1e-12);
  EXPECT_TRUE(f.sliding);
}

TEST(StictionTest, StandingRobotDoesNotCreep) {
  // The regularized law lets a loaded toe creep whenever the leg pushes
  // sideways; the anchor holds it. The robot is put down standing, valves
  // closed, and settles on its leg: the toe is loaded sideways while the
  // leg and body find their rest.
  auto creep = [](FrictionModel fm) {
    ModelParams mp;
    mp.contact.friction_model = fm;
    mp.simulation.integrator = IntegratorScheme::kRkm;
    KenkenModel model(mp);
    InitialCondition standing;
    standing.kind = InitialCondition::Kind::kStanding;
    SimTK::State s = model.initialState(standing);
    model.multibodySystem().realize(s, SimTK::Stage::Velocity);
    const double x0 = model.contact().evaluate(s).p_WT[0];
    SimTK::RungeKuttaMersonIntegrator integ(model.multibodySystem());
    integ.setAccuracy(1e-6);
    SimTK::TimeStepper ts(model.multibodySystem(), integ);
    ts.initialize(s);
    ts.stepTo(0.3);
    model.multibodySystem().realize(ts.getState(), SimTK::Stage::Velocity);
    return std::abs(model.contact().evaluate(ts.getState()).p_WT[0] - x0);
  };
  const double held = creep(FrictionModel::kStiction);
  const double crept = creep(FrictionModel::kRegularized);
  // Stuck: within the anchor's elastic travel μN/k_t (2 mm at full weight).
  EXPECT_LT(held, 2.5e-3);
  EXPECT_LT(held, crept);
}

}  // namespace
}  // namespace hoptune::sim
