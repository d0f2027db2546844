#include "sim/hydraulic_actuator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "sim/actuator_rig.h"
#include "sim/input_schedule.h"
#include "test_util.h"

namespace hoptune::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Cylinder areas computed here from the diameters, independently of
/// HydraulicParams::capArea()/rodArea().
double capArea(const HydraulicParams& hp) { return kPi / 4 * hp.bore_diameter * hp.bore_diameter; }
double rodArea(const HydraulicParams& hp) {
  return capArea(hp) - kPi / 4 * hp.rod_diameter * hp.rod_diameter;
}

/// Parameters of an ideal actuator: no seal friction, no leakage.
HydraulicParams ideal() {
  HydraulicParams hp;
  hp.coulomb_friction = 0;
  hp.viscous_friction = 0;
  hp.internal_leakage = 0;
  hp.external_leakage = 0;
  return hp;
}

OpenLoopSchedule constantCurrent(double i) {
  ChannelSchedule c;
  c.kind = ChannelSchedule::Kind::kConstant;
  c.value = i;
  return OpenLoopSchedule(c, ChannelSchedule{});
}

ActuatorState add(const ActuatorState& a, const ActuatorState& d, double h) {
  return {a.spool + h * d.spool, a.spool_rate + h * d.spool_rate, a.c1 + h * d.c1,
          a.c2 + h * d.c2};
}

/// One classical RK4 step of the actuator ODE with the piston motion given as
/// a function of time.
ActuatorState rk4Step(const HydraulicParams& hp, const ActuatorState& s, double current,
                      const std::function<PistonMotion(double)>& motion, double t, double h) {
  auto f = [&](const ActuatorState& y, double tt) {
    return evaluateActuator(hp, y, current, motion(tt)).derivative;
  };
  const ActuatorState k1 = f(s, t);
  const ActuatorState k2 = f(add(s, k1, h / 2), t + h / 2);
  const ActuatorState k3 = f(add(s, k2, h / 2), t + h / 2);
  const ActuatorState k4 = f(add(s, k3, h), t + h);
  ActuatorState out = s;
  out.spool += h / 6 * (k1.spool + 2 * k2.spool + 2 * k3.spool + k4.spool);
  out.spool_rate += h / 6 * (k1.spool_rate + 2 * k2.spool_rate + 2 * k3.spool_rate + k4.spool_rate);
  out.c1 += h / 6 * (k1.c1 + 2 * k2.c1 + 2 * k3.c1 + k4.c1);
  out.c2 += h / 6 * (k1.c2 + 2 * k2.c2 + 2 * k3.c2 + k4.c2);
  return out;
}

// ---------------------------------------------------------------------------
// Static force, eq. (12).

TEST(HydraulicActuatorTest, ForceIsPressureTimesAreaLessFriction) {
  const HydraulicParams hp;
  const double A1 = capArea(hp), A2 = rodArea(hp);
  // Products and sums of O(1e3) N terms: 1e-9 relative is far above double
  // rounding and far below any formula error.
  EXPECT_NEAR(hp.capArea(), A1, 1e-12 * A1);
  EXPECT_NEAR(hp.rodArea(), A2, 1e-12 * A2);
  for (double p1 : {0.1, 0.6, 1.05}) {
    for (double p2 : {0.0, 0.3, 0.9}) {
      for (double xdot : {-0.3, 0.0, 0.002, 1.5}) {
        const ActuatorState s{0.2, 0.0, chamberState(hp, p1 * hp.supply_pressure),
                              chamberState(hp, p2 * hp.supply_pressure)};
        const ActuatorOutput out = evaluateActuator(hp, s, 0.0, PistonMotion{0.05, xdot});
        const double P1 = p1 * hp.supply_pressure, P2 = p2 * hp.supply_pressure;
        const double pressure_force = P1 * A1 - P2 * A2;
        const double friction = hp.coulomb_friction * std::tanh(xdot / hp.friction_velocity) +
                                hp.viscous_friction * xdot;
        EXPECT_NEAR(out.P1, P1, 1e-9 * hp.supply_pressure);
        EXPECT_NEAR(out.P2, P2, 1e-9 * hp.supply_pressure);
        EXPECT_NEAR(out.pressure_force, pressure_force, 1e-9 * hp.supply_pressure * A1);
        EXPECT_NEAR(out.friction, friction, 1e-9 * hp.supply_pressure * A1);
        EXPECT_NEAR(out.force, pressure_force - friction, 1e-9 * hp.supply_pressure * A1);
        // F_f has the sign of ẋ, so the net force opposes the motion.
        EXPECT_GE(out.friction * xdot, 0.0);
      }
    }
  }
}

TEST(HydraulicActuatorTest, RatedForceMatchesTable1) {
  // Table 1: rated actuator force 2200 N at 14 MPa. The bore was chosen for
  // it; the Table gives 2 to 4 significant figures, so 0.5 %.
  const HydraulicParams hp;
  EXPECT_NEAR(hp.supply_pressure * capArea(hp), 2200.0, 0.005 * 2200.0);
}

TEST(HydraulicActuatorTest, RestStateBalancesTheLoad) {
  // eqs. (9)–(10): a closed valve at rest holds P1 + P2 = P_s and
  // P1 A1 − P2 A2 = F_load.
  const HydraulicParams hp;
  for (double load : {-500.0, 0.0, 300.0}) {
    const ActuatorState s = restState(hp, load);
    const ActuatorOutput out = evaluateActuator(hp, s, 0.0, PistonMotion{0.05, 0.0});
    EXPECT_NEAR(out.P1 + out.P2, hp.supply_pressure, 1e-9 * hp.supply_pressure);
    EXPECT_NEAR(out.pressure_force, load, 1e-9 * hp.supply_pressure * capArea(hp));
    EXPECT_EQ(s.spool, 0.0);
    EXPECT_EQ(s.spool_rate, 0.0);
  }
}

// Blocked bench: with the piston held and no leakage, the only steady state
// of an open valve is the chamber fed from the supply at P_s and the other
// drained to tank; the stall force is then P_s A1 (extending) or −P_s A2.
void expectBlockedStall(double current, double p1_expected, double p2_expected,
                        double force_expected) {
  const HydraulicParams hp = ideal();
  RigOptions opt;
  opt.blocked = true;
  opt.duration = 0.05;  // The chamber time constants are below 1 ms.
  const RigResult r = runActuatorRig(hp, constantCurrent(current), opt);
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_FALSE(r.samples.empty());
  const RigSample& last = r.samples.back();
  // The integrator's accuracy is 1e-5 on pressures scaled by P_s; at a stable
  // equilibrium the error does not accumulate, so 1e-4 P_s (1.4 kPa) is a
  // tenfold margin.
  const double tol = 1e-4 * hp.supply_pressure;
  EXPECT_NEAR(last.out.P1, p1_expected, tol);
  EXPECT_NEAR(last.out.P2, p2_expected, tol);
  EXPECT_NEAR(last.out.force, force_expected, tol * capArea(hp));
  EXPECT_EQ(last.xdot, 0.0);  // blocked
}

TEST(HydraulicActuatorTest, BlockedBenchStallsAtSupplyPressureTimesArea) {
  const HydraulicParams hp = ideal();
  expectBlockedStall(+hp.rated_current, hp.supply_pressure, hp.tank_pressure,
                     hp.supply_pressure * capArea(hp) - hp.tank_pressure * rodArea(hp));
  // Table 1's rated force comes out of the bench, not only out of the formula.
  // 0.5 %: see RatedForceMatchesTable1.
  RigOptions opt;
  opt.blocked = true;
  opt.duration = 0.05;
  const RigResult r = runActuatorRig(hp, constantCurrent(0.5 * hp.rated_current), opt);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_NEAR(r.samples.back().out.force, 2200.0, 0.005 * 2200.0)
      << "half current stalls at the same force: a blocked flow valve is a pressure source";
}

TEST(HydraulicActuatorTest, BlockedBenchNegativeCurrentStallsRetracting) {
  const HydraulicParams hp = ideal();
  expectBlockedStall(-hp.rated_current, hp.tank_pressure, hp.supply_pressure,
                     hp.tank_pressure * capArea(hp) - hp.supply_pressure * rodArea(hp));
}

TEST(HydraulicActuatorTest, ChamberStateRoundTripsAndNeverGoesBelowVapourPressure) {
  const HydraulicParams hp;
  for (double P : {hp.vapour_pressure + 1.0, -5e4, 0.0, 1e5, 2e6, 1.4e7, hp.relief_pressure}) {
    // softplus and its inverse in double: 1e-9 relative to the larger of P
    // and the knee pressure.
    EXPECT_NEAR(chamberPressure(hp, chamberState(hp, P)), P,
                1e-9 * std::max(std::abs(P), hp.air_knee_pressure))
        << "P = " << P;
  }
  // Any state, however deep into cavitation, maps to at least the vapour
  // pressure (a cavity: P stays there), and pressure never falls as the
  // state grows; above the vapour pressure it rises strictly.
  double last = -1e300;
  for (double c = -1.0; c <= 1.2; c += 0.01) {
    const double P = chamberPressure(hp, c);
    EXPECT_GE(P, hp.vapour_pressure);
    EXPECT_GE(P, last);
    if (last > hp.vapour_pressure + 1.0) {  // (closer, P − P_v is below the ulp of P_v)
      EXPECT_GT(P, last) << "c = " << c;
    }
    last = P;
  }
}

TEST(HydraulicActuatorTest, ClosedChamberStiffnessIsTheBulkModulus) {
  // eq. (5) with no flow: V/β_e dP = −dV. With the valve closed and no
  // leakage, extending the piston by dx changes P1 by −β_e A1 dx / V1 and P2
  // by +β_e A2 dx / V2, at the working pressures where the oil has its full
  // bulk modulus. dx = 10 µm keeps dV/V near 1e-4, so the linearisation
  // and the bulk modulus' fall-off near vapour pressure (1e-11 at 5 MPa)
  // stay below 1e-3 of the change.
  const HydraulicParams hp = ideal();
  const double x0 = hp.stroke / 2, dx = 1e-5, T = 1e-3;
  const auto motion = [&](double t) {
    return PistonMotion{x0 + dx * t / T, dx / T};
  };
  ActuatorState s = restState(hp);
  const double P1_0 = chamberPressure(hp, s.c1), P2_0 = chamberPressure(hp, s.c2);
  const double h = 1e-6;
  for (int k = 0; k < static_cast<int>(T / h + 0.5); ++k)
    s = rk4Step(hp, s, 0.0, motion, k * h, h);
  const double A1 = capArea(hp), A2 = rodArea(hp);
  const double V1 = hp.dead_volume + A1 * x0, V2 = hp.dead_volume + A2 * (hp.stroke - x0);
  const double dP1 = -hp.bulk_modulus * A1 * dx / V1;
  const double dP2 = hp.bulk_modulus * A2 * dx / V2;
  EXPECT_NEAR(chamberPressure(hp, s.c1) - P1_0, dP1, 1e-3 * std::abs(dP1));
  EXPECT_NEAR(chamberPressure(hp, s.c2) - P2_0, dP2, 1e-3 * std::abs(dP2));
}

// ---------------------------------------------------------------------------
// Steady no-load speed, eq. (2) applied to both lands.

TEST(HydraulicActuatorTest, NoLoadSpeedFormulaSatisfiesOrificeLawAndForceBalance) {
  // Independent check of noLoadSpeed's closed form: at that speed the two
  // land drops given by the orifice law Q = K_v u √Δp must leave the piston
  // in force balance, P1 A1 = P2 A2.
  const HydraulicParams hp;
  const double A1 = capArea(hp), A2 = rodArea(hp);
  const double Kv = hp.rated_flow / std::sqrt(hp.rated_drop / 2);  // half the drop per land
  for (double u : {0.1, 0.5, 1.0}) {
    const double v = noLoadSpeed(hp, u);
    const double P1 = hp.supply_pressure - std::pow(A1 * v / (Kv * u), 2);
    const double P2 = hp.tank_pressure + std::pow(A2 * v / (Kv * u), 2);
    // Force balance to 1e-9 of the rated force: rounding only.
    EXPECT_NEAR(P1 * A1, P2 * A2, 1e-9 * hp.supply_pressure * A1) << "u = " << u;
    EXPECT_NEAR(noLoadSpeed(hp, u), u * noLoadSpeed(hp, 1.0), 1e-12);
  }
}

TEST(HydraulicActuatorTest, NoLoadSpeedMatchesTable1RatedSpeed) {
  // Table 1: rated actuator speed 2.21 m/s at 14 MPa; rated_flow was chosen
  // for it. 1 %: the Table's three significant figures.
  EXPECT_NEAR(noLoadSpeed(HydraulicParams{}, 1.0), 2.21, 0.01 * 2.21);
}

// Runs the bench with a light load from one end of the stroke and returns
// the mean speed while the piston crosses the middle of it.
double measuredSteadySpeed(const HydraulicParams& hp, double current, double v_expected) {
  RigOptions opt;
  opt.load_mass = 0.1;  // with the piston 0.25 kg: light, so the transient is short
  const bool extend = current > 0;
  opt.x0 = extend ? 0.005 : hp.stroke - 0.005;
  opt.duration = 0.02 + 0.11 / v_expected;  // settling plus the travel to the other end
  opt.output_interval = 0.0005;
  const RigResult r = runActuatorRig(hp, constantCurrent(current), opt);
  EXPECT_TRUE(r.error.empty()) << r.error;
  // The window [0.03, 0.09] m of the 0.115 m stroke starts after the valve
  // (ω_n = 2π·250 Hz, ζ = 0.7: 2 % settling in 4/(ζω_n) ≈ 3.6 ms) and the
  // oil column (≈ 700 Hz with this load) have settled, and ends before the
  // end stop.
  const double x_a = extend ? 0.03 : 0.09, x_b = extend ? 0.09 : 0.03;
  const RigSample* a = nullptr;
  const RigSample* b = nullptr;
  for (const RigSample& s : r.samples) {
    if (a == nullptr && (extend ? s.x >= x_a : s.x <= x_a)) a = &s;
    if (b == nullptr && (extend ? s.x >= x_b : s.x <= x_b)) b = &s;
  }
  EXPECT_NE(a, nullptr);
  EXPECT_NE(b, nullptr);
  if (a == nullptr || b == nullptr) return NAN;
  return std::abs(b->x - a->x) / (b->t - a->t);
}

// 1e-4 relative: the analytic speed neglects only the √Δp regularisation
// (land drops ≈ 3–10 MPa ≫ δ = 10 kPa: a 1e-6 effect) and the load mass (no
// acceleration at steady speed); the integrator's relative accuracy 1e-5 on x
// over a 60 mm window allows about 2e-5. (Measured: 4e-7.) A wrong flow
// gain, area or land drop is a percent-level error.
constexpr double kSpeedTol = 1e-4;

TEST(HydraulicActuatorTest, BenchNoLoadSpeedMatchesOrificeLaw) {
  const HydraulicParams hp = ideal();
  for (double fraction : {1.0, 0.5}) {
    const double v_analytic = noLoadSpeed(hp, fraction);
    const double v = measuredSteadySpeed(hp, fraction * hp.rated_current, v_analytic);
    EXPECT_NEAR(v, v_analytic, kSpeedTol * v_analytic) << "valve opening " << fraction;
  }
}

TEST(HydraulicActuatorTest, BenchNoLoadRetractionSpeedMatchesOrificeLaw) {
  // Retracting, the supply feeds the rod end and the cap end drains:
  // P2 = P_s − (A2 v / K_v u)², P1 = P_t + (A1 v / K_v u)², and P1 A1 = P2 A2
  // give v = K_v u √((A2 P_s − A1 P_t)/(A1³ + A2³)), i.e. √(A2/A1) times the
  // extension speed when P_t = 0.
  const HydraulicParams hp = ideal();
  const double A1 = capArea(hp), A2 = rodArea(hp);
  const double Kv = hp.rated_flow / std::sqrt(hp.rated_drop / 2);
  const double v_analytic = Kv * std::sqrt((A2 * hp.supply_pressure - A1 * hp.tank_pressure) /
                                           (A1 * A1 * A1 + A2 * A2 * A2));
  const double v = measuredSteadySpeed(hp, -hp.rated_current, v_analytic);
  EXPECT_NEAR(v, v_analytic, kSpeedTol * v_analytic);
  EXPECT_LT(v, noLoadSpeed(hp, 1.0));  // the annulus side is the slow side
}

// ---------------------------------------------------------------------------
// Servovalve, eq. (1): second-order current filter.

TEST(HydraulicActuatorTest, SpoolStepResponseIsSecondOrder) {
  const HydraulicParams hp;
  const double wn = 2 * kPi * hp.valve_frequency;
  const double zeta = hp.valve_damping;
  ASSERT_LT(zeta, 1.0);
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  const double step = 0.6;  // of the rated current
  auto analytic = [&](double t) {
    return step * (1 - std::exp(-zeta * wn * t) / std::sqrt(1 - zeta * zeta) *
                           std::sin(wd * t + std::acos(zeta)));
  };
  // ω_n h = 1.6e-3: RK4's global error is O((ω_n h)^4) ≈ 1e-11 of the step.
  const double h = 1e-6;
  const double t_end = 0.02;  // 12 time constants 1/(ζω_n)
  ActuatorState s = restState(hp);
  const auto fixed = [](double) { return PistonMotion{0.05, 0.0}; };
  double max_err = 0, peak = 0, t_peak = 0, t_settle = 0;
  for (int k = 1; k * h <= t_end + 1e-12; ++k) {
    s = rk4Step(hp, s, step * hp.rated_current, fixed, (k - 1) * h, h);
    const double t = k * h;
    max_err = std::max(max_err, std::abs(s.spool - analytic(t)));
    if (s.spool > peak) {
      peak = s.spool;
      t_peak = t;
    }
    if (std::abs(s.spool - step) > 0.02 * step) t_settle = t;
  }
  EXPECT_LT(max_err, 1e-8 * step);  // 1e3 × the RK4 error estimate above
  // Overshoot exp(−πζ/√(1−ζ²)) = 4.6 % for ζ = 0.7.
  const double overshoot = std::exp(-kPi * zeta / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(peak / step - 1, overshoot, 1e-6);  // peak located to O(h²) in value
  EXPECT_NEAR(t_peak, kPi / wd, 2 * h);          // on the grid: within two steps
  // 2 % settling: the envelope e^(−ζω_n t)/√(1−ζ²) bounds the error, so the
  // response must be settled by the time the envelope drops below 2 %, and
  // (for ζ = 0.7, whose overshoot is above 2 %) not before the first peak.
  const double t_envelope = -std::log(0.02 * std::sqrt(1 - zeta * zeta)) / (zeta * wn);
  EXPECT_LE(t_settle, t_envelope);
  EXPECT_GT(t_settle, t_peak);
  // The scaled states: d(spool)/dt = ω_n · spool_rate.
  ActuatorState probe = restState(hp);
  probe.spool = 0.1;
  probe.spool_rate = 0.25;
  const ActuatorOutput probed = evaluateActuator(hp, probe, 0.0, PistonMotion{0.05, 0.0});
  EXPECT_NEAR(probed.derivative.spool, wn * 0.25, 1e-9 * wn);
}

TEST(HydraulicActuatorTest, ValveOpeningSaturatesAtRatedStroke) {
  const HydraulicParams hp;
  for (double spool : {-3.0, -1.0, -0.4, 0.0, 0.7, 1.0, 2.5}) {
    const ActuatorOutput out =
        evaluateActuator(hp, ActuatorState{spool, 0, restState(hp).c1,
                                           restState(hp).c2},
                         0.0, PistonMotion{0.05, 0.0});
    EXPECT_EQ(out.opening, std::clamp(spool, -1.0, 1.0));
  }
}

// ---------------------------------------------------------------------------
// Pressure bounds under forced motion.

struct PressureRange {
  double lo = 1e300, hi = -1e300;
};

/// Drives the piston with x = x_mid + a sin(ωt) for `cycles` periods against
/// the valve held at `current`, integrating the pure ODE with RK4, and returns
/// the range of both chamber pressures.
PressureRange forcedMotionPressures(const HydraulicParams& hp, double current, double a,
                                    double f, int cycles) {
  const double w = 2 * kPi * f;
  const double x_mid = hp.stroke / 2;
  const auto motion = [&](double t) {
    return PistonMotion{x_mid + a * std::sin(w * t), a * w * std::cos(w * t)};
  };
  ActuatorState s = restState(hp);
  s.spool = current / hp.rated_current;  // the valve is already where the current holds it
  // RK4 stability: the stiffest mode is a chamber near zero valve drop, where
  // the regularised orifice has slope K_v/√δ; with the smallest chamber
  // volume this gives a rate β_e K_v/(√δ V) ≈ 1e5 1/s, so h = 1 µs is ten
  // times inside RK4's stability limit (2.8/rate).
  const double h = 1e-6;
  PressureRange r;
  const int n = static_cast<int>(cycles / f / h);
  for (int k = 0; k < n; ++k) {
    s = rk4Step(hp, s, current, motion, k * h, h);
    for (double p : {chamberPressure(hp, s.c1), chamberPressure(hp, s.c2)}) {
      r.lo = std::min(r.lo, p);
      r.hi = std::max(r.hi, p);
    }
  }
  return r;
}

void expectPressuresBounded(double current) {
  const HydraulicParams hp;
  // 40 mm at 20 Hz: peak speed 5 m/s, more than twice the no-load speed, so
  // the valve cannot keep up: the compressed chamber must blow off through
  // the relief valve and the expanding one cavitates.
  const double a = 0.04, f = 20.0;
  const double v_max = 2 * kPi * f * a;
  const PressureRange r = forcedMotionPressures(hp, current, a, f, 3);
  // Upper bound: above P_relief + Q_max/G the relief valve alone passes more
  // than the largest possible inflow, so the pressure must fall. Q_max is the
  // displacement flow A1·v_max plus the internal leakage from the other
  // chamber (at most C_ip·(P_relief − P_vapour) plus its override); the
  // valve only removes oil from a chamber above supply pressure.
  const double G = hp.relief_conductance;
  const double leak_max = hp.internal_leakage * 2 * hp.relief_pressure;
  const double q_max = capArea(hp) * v_max + leak_max;
  const double p_hi = hp.relief_pressure + q_max / G;
  EXPECT_LE(r.hi, p_hi) << "override tolerance " << q_max / G << " Pa";
  // The bound must not be vacuous: the relief valve did open.
  EXPECT_GT(r.hi, hp.relief_pressure);
  // Lower bound: a cavitating chamber stays at vapour pressure; 1 kPa covers
  // the RK4 step's approach to it and is a third of the gap to absolute
  // vacuum (−101.325 kPa gauge), which no chamber may ever reach.
  EXPECT_GE(r.lo, hp.vapour_pressure - 1e3);
  EXPECT_GT(r.lo, -101325.0);
  // And it did cavitate (the bound was exercised): below half the vapour pressure.
  EXPECT_LT(r.lo, 0.5 * hp.vapour_pressure);
}

TEST(HydraulicActuatorTest, PressuresBoundedAgainstClosedValve) { expectPressuresBounded(0.0); }

TEST(HydraulicActuatorTest, PressuresBoundedAgainstOpenValve) {
  const HydraulicParams hp;
  expectPressuresBounded(hp.rated_current);
  expectPressuresBounded(-hp.rated_current);
}

// ---------------------------------------------------------------------------
// Conditioning of the scaled states (hydraulic_actuator.h: the states are
// "scaled to be of order one so that the integrator's absolute error control
// treats them sensibly").

TEST(HydraulicActuatorTest, CavitatedChamberStateIsWellConditioned) {
  // The integrator accepts an error of about accuracy × 1 in every scaled
  // state, which is accuracy × P_s in a compressed chamber's pressure,
  // wherever the chamber is. For that to be sensible, such an error must not
  // grow much through the dynamics. Here a closed valve's cap-end chamber is
  // expanded by a piston excursion and recompressed (the rod end stays below
  // the relief pressure). A perturbation of 1e-6 in c1 (about 14 Pa when
  // compressed) at the largest excursion is what an integrator at accuracy
  // 1e-6 may introduce there. While the chamber is liquid, the continuity
  // equation carries it through unchanged (amplification 1). When the
  // chamber has cavitated, the state measures the vapour cavity linearly, so
  // the error must not have grown beyond 20× (280 Pa) after recompression
  // either: otherwise the state after every cavitation is integrator noise.
  const HydraulicParams hp = ideal();
  const double T = 0.02, x0 = hp.stroke / 2;
  const double h = 1e-7;  // RK4 converged to well below 1 Pa here
  const int n = static_cast<int>(T / h + 0.5);
  const double eps = 1e-6;
  // Returns the pressure change at the end caused by the mid-way perturbation.
  auto amplification = [&](double a, double* p1_mid) {
    const auto motion = [&](double t) {
      const double s = std::sin(kPi * t / T), c = std::cos(kPi * t / T);
      return PistonMotion{x0 + a * s * s, a * 2 * s * c * kPi / T};
    };
    double end[2];
    for (int run = 0; run < 2; ++run) {
      ActuatorState s = restState(hp);
      for (int k = 0; k < n; ++k) {
        if (k == n / 2) {
          *p1_mid = chamberPressure(hp, s.c1);
          if (run == 1) s.c1 += eps;
        }
        s = rk4Step(hp, s, 0.0, motion, k * h, h);
      }
      end[run] = chamberPressure(hp, s.c1);
    }
    return (end[1] - end[0]) / (eps * hp.supply_pressure);
  };
  double p_mid = 0;
  // 0.3 mm: the chamber stays liquid (about 1.5 MPa at the deepest point).
  const double liquid = amplification(0.3e-3, &p_mid);
  ASSERT_GT(p_mid, 0.5e6);
  EXPECT_NEAR(liquid, 1.0, 0.05);  // the bulk modulus changes a little with P
  // 0.8 mm: the chamber cavitates (the 0.63 mm that empties it, and more).
  const double cavitated = amplification(0.8e-3, &p_mid);
  ASSERT_LT(p_mid, hp.tank_pressure) << "the excursion must cavitate the chamber";
  EXPECT_LT(std::abs(cavitated), 20.0)
      << "a " << eps * hp.supply_pressure << " Pa error in the cavitated chamber became "
      << cavitated * eps * hp.supply_pressure << " Pa after recompression";
}

}  // namespace
}  // namespace hoptune::sim
