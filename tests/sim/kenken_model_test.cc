#include "sim/kenken_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/simulation.h"

namespace hoptune::sim {
namespace {

/// Direction of a link at absolute angle `a`, counter-clockwise from −z_B
/// (docs/conventions.md): (x_B, z_B) = (sin a, −cos a).
struct P2 {
  double x, z;
};
P2 dir(double a) { return {std::sin(a), -std::cos(a)}; }
P2 operator+(P2 a, P2 b) { return {a.x + b.x, a.z + b.z}; }
P2 operator-(P2 a, P2 b) { return {a.x - b.x, a.z - b.z}; }
P2 operator*(double k, P2 a) { return {k * a.x, k * a.z}; }
double norm(P2 a) { return std::hypot(a.x, a.z); }

/// Link angles from the joint angles, docs/conventions.md.
struct LinkAngles {
  double a1, a2, a3;
};
LinkAngles linkAngles(double q1, double q2, double q3) {
  const double a1 = -q1;
  const double a2 = a1 + q2;
  return {a1, a2, a2 - q3};
}

/// q2 of the ideal linkage for virtual leg length r: r = l √(5 + 4 cos q2),
/// flexed (q2 < 0).
double kneeForLength(double r, double l) { return -std::acos((r * r / (l * l) - 5) / 4); }

/// The leg's inertia about the hip axis with the knee and ankle held: the
/// diagonal entry of the mass matrix for the hip's generalized speed. That
/// entry is J_hᵀ M J_h for the motion in which only the hip turns, i.e. the
/// thigh, shank and foot rotating rigidly about the hip axis with the body
/// still, which is exactly "leg inertia around hip" (Table 1).
double legInertiaAboutHip(const KenkenModel& model, double q1, double q2) {
  SimTK::State s = model.defaultState();
  Configuration c;
  c.z = 1.0;
  c.q1 = q1;
  c.q2 = q2;
  c.q3 = q2;
  model.setConfiguration(s, c);
  model.multibodySystem().realize(s, SimTK::Stage::Position);
  SimTK::Matrix M;
  model.matter().calcM(s, M);
  const SimTK::MobilizedBody& shank = model.foot().getParentMobilizedBody();
  const SimTK::MobilizedBody& thigh = shank.getParentMobilizedBody();
  const int i = thigh.getFirstUIndex(s);
  return M(i, i);
}

/// The same inertia computed by hand from the link parameters: slender rods,
/// each m l²/12 about its CM plus m |p_HC|² (parallel axes).
double legInertiaByHand(const ModelParams& p, double q1, double q2) {
  const LegParams& leg = p.leg;
  const LinkAngles a = linkAngles(q1, q2, q2);
  const P2 knee = leg.thigh.length * dir(a.a1);
  const P2 ankle = knee + leg.shank.length * dir(a.a2);
  const P2 c_thigh = leg.thigh.com_fraction * leg.thigh.length * dir(a.a1);
  const P2 c_shank = knee + leg.shank.com_fraction * leg.shank.length * dir(a.a2);
  const P2 c_foot = ankle + leg.foot.com_fraction * leg.foot.length * dir(a.a3);
  auto rod = [](const LinkParams& l, P2 c) {
    return l.mass * l.length * l.length / 12 + l.mass * (c.x * c.x + c.z * c.z);
  };
  return rod(leg.thigh, c_thigh) + rod(leg.shank, c_shank) + rod(leg.foot, c_foot);
}

TEST(KenkenModelTest, TotalMassMatchesTable1) {
  const KenkenModel model{ModelParams{}};
  const SimTK::State s = model.defaultState();
  model.multibodySystem().realize(s, SimTK::Stage::Position);
  // Table 1: total 13.26 kg, leg 3.60 kg; a sum of four masses, so only
  // rounding separates them (1e-9 kg).
  EXPECT_NEAR(model.matter().calcSystemMass(s), 13.26, 1e-9);
  EXPECT_NEAR(model.matter().calcSystemMass(s) - model.params().body.mass, 3.60, 1e-9);
}

TEST(KenkenModelTest, LegInertiaAboutHipMatchesHandComputation) {
  // Without the reflected piston inertia the Simbody leg is three rods:
  // the mass matrix entry and the hand sum agree to rounding (1e-12 kg·m² of
  // a 0.1 kg·m² quantity).
  ModelParams p;
  p.hydraulics.piston_mass = 0.0;
  const KenkenModel model(p);
  for (double q1 : {-0.8, 0.0, 0.4}) {
    for (double q2 : {p.leg.knee_min, -1.25, p.leg.knee_max}) {
      EXPECT_NEAR(legInertiaAboutHip(model, q1, q2), legInertiaByHand(p, q1, q2), 1e-12)
          << "q1 = " << q1 << ", q2 = " << q2;
    }
  }
}

TEST(KenkenModelTest, LegInertiaAboutHipMatchesTable1) {
  // Table 1: leg inertia around the hip 0.13 kg·m² at the longest leg
  // (0.52 m) and 0.07 kg·m² at the shortest (0.31 m). The link CM positions
  // are our choice (studies/models/kenken.yaml), made to reproduce these;
  // 5 %: the Table's two significant figures (0.13 means 0.125–0.135).
  const ModelParams p;
  const KenkenModel model(p);
  const double l = p.leg.shank.length;
  const double i_max = legInertiaAboutHip(model, 0.0, kneeForLength(0.52, l));
  const double i_min = legInertiaAboutHip(model, 0.0, kneeForLength(0.31, l));
  EXPECT_NEAR(i_max, 0.13, 0.05 * 0.13);
  EXPECT_NEAR(i_min, 0.07, 0.05 * 0.07);
  // Rotating the whole leg about the hip does not change its inertia about it.
  EXPECT_NEAR(legInertiaAboutHip(model, 0.5, kneeForLength(0.52, l)), i_max, 1e-12);
  // The knee stops are the Table's leg-length range, which it gives to the
  // centimetre; the stops reproduce it to 1 mm.
  auto length = [&](double q2) { return l * std::sqrt(5 + 4 * std::cos(q2)); };
  EXPECT_NEAR(length(p.leg.knee_max), 0.52, 1e-3);
  EXPECT_NEAR(length(p.leg.knee_min), 0.31, 1e-3);
}

// Closed-form kinematics of O(0.5 m) lengths: 1e-12 is a thousand times
// double rounding and catches any formula or frame error.
constexpr double kKinTol = 1e-12;

TEST(KenkenModelTest, IdealLinkageVirtualLegMatchesConventions) {
  const KenkenModel model{ModelParams{}};
  const double l = model.params().leg.shank.length;
  SimTK::State s = model.defaultState();
  for (double q1 : {-1.0, -0.3, 0.0, 0.45}) {
    for (double q2 : {-2.0, -1.3, -0.6}) {
      Configuration c;
      c.x = 0.3;
      c.z = 0.8;
      c.phi = 0.2;  // the body frame must not care about the body's pose
      c.q1 = q1;
      c.q2 = q2;
      c.q3 = q2;
      model.setConfiguration(s, c);
      model.multibodySystem().realize(s, SimTK::Stage::Position);
      const SimTK::Vec2 p_BT = model.toeInBody(s);
      const double r = l * std::sqrt(5 + 4 * std::cos(q2));
      const double theta = -q1 + std::atan2(std::sin(q2), 2 + std::cos(q2));
      EXPECT_NEAR(std::hypot(p_BT[0], p_BT[1]), r, kKinTol);
      EXPECT_NEAR(std::atan2(p_BT[0], -p_BT[1]), theta, kKinTol);
      const Sample smp = model.sample(s);
      EXPECT_NEAR(smp.r, r, kKinTol);
      EXPECT_NEAR(smp.theta, theta, kKinTol);
      EXPECT_NEAR(smp.r_ideal, r, kKinTol);
      EXPECT_NEAR(smp.theta_ideal, theta, kKinTol);
    }
  }
}

TEST(KenkenModelTest, ToePositionMatchesLinkAnglesForAnyAnkle) {
  // With q3 ≠ q2 the toe is the sum of the three link vectors at the
  // absolute angles of docs/conventions.md, and the toe in W is the hip plus
  // the body-frame vector turned by φ.
  const KenkenModel model{ModelParams{}};
  const auto& leg = model.params().leg;
  SimTK::State s = model.defaultState();
  for (double q3 : {-2.4, -1.0, -0.2}) {
    Configuration c;
    c.x = -0.2;
    c.z = 0.9;
    c.phi = -0.3;
    c.q1 = 0.25;
    c.q2 = -1.1;
    c.q3 = q3;
    model.setConfiguration(s, c);
    model.multibodySystem().realize(s, SimTK::Stage::Velocity);
    const LinkAngles a = linkAngles(c.q1, c.q2, c.q3);
    const P2 toe = leg.thigh.length * dir(a.a1) + leg.shank.length * dir(a.a2) +
                   leg.foot.length * dir(a.a3);
    const SimTK::Vec2 p_BT = model.toeInBody(s);
    EXPECT_NEAR(p_BT[0], toe.x, kKinTol);
    EXPECT_NEAR(p_BT[1], toe.z, kKinTol);
    const Sample smp = model.sample(s);
    EXPECT_NEAR(smp.toe_x, c.x + std::cos(c.phi) * toe.x - std::sin(c.phi) * toe.z, kKinTol);
    EXPECT_NEAR(smp.toe_z, c.z + std::sin(c.phi) * toe.x + std::cos(c.phi) * toe.z, kKinTol);
  }
}

TEST(KenkenModelTest, LegSpringIsAtRestInTheParallelogram) {
  // The spring runs from the thigh anchor (spring_lever above the knee) to
  // the heel (spring_lever behind the ankle, away from the toe). With q3 = q2
  // the four points form a parallelogram with the shank, so the spring has
  // the shank's length, its rest length. Otherwise its vector is
  // l d(a2) + s (d(a1) − d(a3)); stretched it pulls with spring_stiffness,
  // pushed it is a closed-coil strut of spring_solid_stiffness
  // (src/sim/leg_spring.h). At rest the damping terms vanish.
  const KenkenModel model{ModelParams{}};
  const auto& leg = model.params().leg;
  SimTK::State s = model.defaultState();
  for (double q2 : {leg.knee_min, -1.3, leg.knee_max}) {
    for (double dq3 : {0.0, -0.3, 0.2}) {
      Configuration c;
      c.z = 1.0;
      c.q1 = -0.2;
      c.q2 = q2;
      c.q3 = q2 + dq3;
      model.setConfiguration(s, c);
      const LinkAngles a = linkAngles(c.q1, c.q2, c.q3);
      const double stretch =
          norm(leg.shank.length * dir(a.a2) + leg.spring_lever * (dir(a.a1) - dir(a.a3))) -
          leg.shank.length;
      const double k = stretch >= 0 ? leg.spring_stiffness : leg.spring_solid_stiffness;
      // k ≤ 1e6 N/m times ~1e-16 m of rounding in the length: 1e-8 N is ample.
      EXPECT_NEAR(model.sample(s).spring_force, k * stretch, 1e-8)
          << "q2 " << q2 << " dq3 " << dq3;
      if (dq3 == 0.0) {
        EXPECT_NEAR(model.sample(s).spring_force, 0.0, 1e-8);
      }
    }
  }
  // Sign: q3 below q2 stretches the spring (the `bottom` event of Table 2
  // relies on q3 falling while the spring is stretched).
  Configuration c;
  c.z = 1.0;
  c.q2 = -1.3;
  c.q3 = -1.5;
  model.setConfiguration(s, c);
  EXPECT_GT(model.sample(s).spring_force, 0.0);
}

TEST(KenkenModelTest, NominalPosePutsToeUnderCentreOfMass) {
  const KenkenModel model{ModelParams{}};
  for (double r : {0.35, 0.45, 0.50}) {
    for (double toe_height : {0.0, 0.1}) {
      const Configuration c = model.nominalPose(r, toe_height);
      EXPECT_EQ(c.phi, 0.0);
      EXPECT_EQ(c.q3, c.q2);  // ideal linkage
      SimTK::State s = model.defaultState();
      model.setConfiguration(s, c);
      const Sample smp = model.sample(s);
      // The fixed-point iteration on θ stops at a 1e-12 m CM–toe offset;
      // 1e-9 m allows for a slower final contraction.
      EXPECT_NEAR(smp.cm_x, smp.toe_x, 1e-9) << "r = " << r;
      EXPECT_NEAR(smp.toe_z, toe_height, kKinTol);
      EXPECT_NEAR(smp.r, r, kKinTol);
      // The CM is ahead of the hip (com_x > 0), so the toe is too: θ > 0.
      EXPECT_GT(smp.theta, 0.0);
    }
  }
  EXPECT_THROW(model.nominalPose(0.60, 0.1), std::runtime_error);  // beyond 3 l = 0.54 m
  EXPECT_THROW(model.nominalPose(0.10, 0.1), std::runtime_error);  // below l = 0.18 m
}

TEST(KenkenModelTest, ReadSensorsReproducesConfiguration) {
  const KenkenModel model{ModelParams{}};
  SimTK::State s = model.defaultState();
  Configuration c;
  c.x = 0.37;
  c.z = 0.61;
  c.phi = -0.12;
  c.q1 = 0.21;
  c.q2 = -1.4;
  c.q3 = -1.33;
  Velocity v;
  v.xd = 0.4;
  v.zd = -0.3;
  v.phid = 0.2;
  v.q1d = 1.0;
  v.q2d = -2.0;
  v.q3d = 0.5;
  s.setTime(1.25);
  model.setConfiguration(s, c);
  model.setVelocity(s, v);
  model.multibodySystem().realize(s, SimTK::Stage::Velocity);
  const controller::SensorReading r = model.readSensors(s);
  // Encoders read the coordinates as they are: exact.
  EXPECT_EQ(r.t, 1.25);
  EXPECT_EQ(r.x, c.x);
  EXPECT_EQ(r.z, c.z);
  EXPECT_EQ(r.phi, c.phi);
  EXPECT_EQ(r.q1, c.q1);
  EXPECT_EQ(r.q2, c.q2);
  EXPECT_EQ(r.q3, c.q3);
  EXPECT_FALSE(r.foot_switch);
  const Velocity back = model.velocity(s);
  EXPECT_EQ(back.xd, v.xd);
  EXPECT_EQ(back.q2d, v.q2d);
}

TEST(KenkenModelTest, FootSwitchClosesAboveThreshold) {
  // N = k δ^1.5 at rest; the switch closes at N = 5 N, i.e. δ = (5/k)^(2/3)
  // = 0.1 mm. Half and twice that penetration are clearly either side.
  const KenkenModel model{ModelParams{}};
  const auto& cp = model.params().contact;
  const double delta_switch = std::pow(cp.switch_threshold / cp.stiffness, 2.0 / 3.0);
  for (double factor : {0.5, 2.0}) {
    const Configuration c = model.nominalPose(0.45, -factor * delta_switch);
    SimTK::State s = model.defaultState();
    model.setConfiguration(s, c);
    model.multibodySystem().realize(s, SimTK::Stage::Velocity);
    EXPECT_EQ(model.readSensors(s).foot_switch, factor > 1.0) << "δ = " << factor << " δ_switch";
    const Sample smp = model.sample(s);
    const double delta = factor * delta_switch;
    // Hertzian force of a ~1e-4 m penetration: relative rounding only.
    EXPECT_NEAR(smp.grf_z, cp.stiffness * delta * std::sqrt(delta), 1e-9 * cp.switch_threshold);
  }
}

TEST(KenkenModelTest, BallisticFlightOfTheCentreOfMass) {
  // High above the ground only gravity acts from outside; the hydraulics,
  // spring and stops are internal, so the system CM follows a parabola even
  // while the leg swings.
  ModelParams p;
  p.simulation.accuracy = 1e-6;
  KenkenModel model(p);
  InitialCondition ic;
  ic.drop_height = 2.0;
  SimTK::State s = model.initialState(ic);
  Velocity v;
  v.xd = 0.7;
  v.zd = 1.2;
  v.phid = 0.8;
  v.q1d = -2.0;  // the leg swings against the stiff closed-valve actuators
  v.q2d = 1.5;
  model.setVelocity(s, v);
  model.multibodySystem().realize(s, SimTK::Stage::Velocity);
  const SimTK::Vec3 c0 = model.matter().calcSystemMassCenterLocationInGround(s);
  const SimTK::Vec3 v0 = model.matter().calcSystemMassCenterVelocityInGround(s);
  RunOptions opt;
  opt.duration = 0.3;
  opt.stop_on_fall = false;
  opt.record = true;
  const RunResult r = runSimulationFrom(model, nullptr, s, opt);
  ASSERT_EQ(r.summary.end, EndReason::kCompleted) << r.summary.detail;
  const double g = p.simulation.gravity;
  // 1e-6 m: the integrator's accuracy (1e-6) on these O(1 m) coordinates,
  // the error it may commit in a single step. Every Runge–Kutta stage sees
  // the CM acceleration −g exactly, so the CM error does not accumulate like
  // the internal motion's (measured: 1e-9 m at accuracies 1e-4 to 1e-6). A
  // gravity, mass or CM-location error shows up at the millimetre level.
  const double tol = 1e-6;
  double apex = -1e9;
  for (const Sample& smp : r.samples) {
    const double t = smp.t;
    ASSERT_FALSE(smp.foot_switch);
    EXPECT_NEAR(smp.cm_x, c0[0] + v0[0] * t, tol) << "t = " << t;
    EXPECT_NEAR(smp.cm_z, c0[1] + v0[1] * t - 0.5 * g * t * t, tol) << "t = " << t;
    apex = std::max(apex, smp.cm_z);
  }
  // The highest 1 ms sample lies within g (0.5 ms)²/2 = 1.2e-6 m of the apex.
  const double apex_analytic = c0[1] + v0[1] * v0[1] / (2 * g);
  EXPECT_LE(apex, apex_analytic + tol);
  EXPECT_GE(apex, apex_analytic - tol - 1.3e-6);
  // The leg really moved: the test exercises internal forces.
  const auto [q1_lo, q1_hi] = std::minmax_element(
      r.samples.begin(), r.samples.end(),
      [](const Sample& a, const Sample& b) { return a.q.q1 < b.q.q1; });
  EXPECT_GT(q1_hi->q.q1 - q1_lo->q.q1, 1e-3);
}

}  // namespace
}  // namespace hoptune::sim
