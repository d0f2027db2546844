#include "sim/hydraulic_actuator.h"

#include <algorithm>
#include <cmath>

namespace hoptune::sim {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

/// Chamber volume at piston position x (eqs. (7)–(8)); the piston is kept
/// inside its stroke by the joint stops, the clamp only protects a transient.
double chamberVolume(const HydraulicParams& hp, int chamber, double x) {
  x = std::clamp(x, 0.0, hp.stroke);
  return chamber == 1 ? hp.dead_volume + hp.capArea() * x
                      : hp.dead_volume + hp.rodArea() * (hp.stroke - x);
}

/// ln(1 + e^u) without overflow.
double softplus(double u) { return u > 30 ? u : std::log1p(std::exp(u)); }
/// Inverse of softplus for y > 0.
double softplusInverse(double y) { return y > 30 ? y : std::log(std::expm1(y)); }

}  // namespace

double chamberPressure(const HydraulicParams& hp, double c) {
  // P − P_v = P_k softplus(c P_s / P_k): c P_s when compressed, falling
  // smoothly to zero over about P_k, the pressure below which entrained air
  // softens the oil (Merritt 1967, §2.5, describes that loss of stiffness;
  // the softplus shape is our choice), and zero once a vapour cavity opens.
  return hp.vapour_pressure +
         hp.air_knee_pressure * softplus(c * hp.supply_pressure / hp.air_knee_pressure);
}

double chamberState(const HydraulicParams& hp, double P) {
  const double y = std::max(P - hp.vapour_pressure, 1e-12 * hp.air_knee_pressure);
  return hp.air_knee_pressure * softplusInverse(y / hp.air_knee_pressure) / hp.supply_pressure;
}

double signedSqrt(double dp, double delta) {
  return dp / std::sqrt(std::sqrt(dp * dp + delta * delta));
}

ActuatorOutput evaluateActuator(const HydraulicParams& hp, const ActuatorState& s,
                                double current, const PistonMotion& m) {
  ActuatorOutput out;
  const double Ps = hp.supply_pressure;
  const double Pt = hp.tank_pressure;
  const double A1 = hp.capArea();
  const double A2 = hp.rodArea();
  const double wn = kTwoPi * hp.valve_frequency;

  // eq. (1), implemented as a current filter as in the paper's Fig. 10:
  // ï_f + 2ζω_n i̇_f + ω_n² i_f = ω_n² i, in units of the rated current.
  const double u_cmd = current / hp.rated_current;
  out.derivative.spool = wn * s.spool_rate;
  out.derivative.spool_rate = wn * (u_cmd - s.spool) - 2.0 * hp.valve_damping * wn * s.spool_rate;

  // Valve saturation: the spool cannot open past its rated stroke.
  const double u = std::clamp(s.spool, -1.0, 1.0);
  out.opening = u;

  const double P1 = chamberPressure(hp, s.c1);
  const double P2 = chamberPressure(hp, s.c2);
  out.P1 = P1;
  out.P2 = P2;

  // eq. (2) per land of a critically centred four-way valve: for u > 0 the
  // supply feeds chamber 1 and chamber 2 drains to tank; for u < 0 the
  // reverse. The signed root lets flow reverse if a chamber is pushed above
  // supply pressure, as it would through a real orifice.
  const double Kv = hp.flowGain();
  const double delta = hp.flow_regularisation;
  if (u >= 0) {
    out.Q1 = Kv * u * signedSqrt(Ps - P1, delta);
    out.Q2 = -Kv * u * signedSqrt(P2 - Pt, delta);
    out.Q_supply = out.Q1;
  } else {
    out.Q1 = Kv * u * signedSqrt(P1 - Pt, delta);
    out.Q2 = -Kv * u * signedSqrt(Ps - P2, delta);
    out.Q_supply = out.Q2;
  }
  out.supply_power = Ps * out.Q_supply;

  // Relief valves from each chamber to tank, linear above the cracking
  // pressure: they bound the pressure when the piston is driven against a
  // closed valve.
  const double Qr1 = hp.relief_conductance * std::max(0.0, P1 - hp.relief_pressure);
  const double Qr2 = hp.relief_conductance * std::max(0.0, P2 - hp.relief_pressure);
  out.Q_relief = Qr1 + Qr2;

  // eq. (6), one chamber at a time, with internal (C_ip) and external (C_ep)
  // leakage, and eq. (5) for each: V/β_e dP/dt = Q_in − dV/dt, written for
  // the chamber state (dP/dc = P_s at full bulk modulus).
  const double Q_internal = hp.internal_leakage * (P1 - P2);
  const double in1 = out.Q1 - A1 * m.xdot - Q_internal - hp.external_leakage * P1 - Qr1;
  const double in2 = out.Q2 + A2 * m.xdot + Q_internal - hp.external_leakage * P2 - Qr2;
  const double scale = hp.bulk_modulus / Ps;
  out.derivative.c1 = scale * in1 / chamberVolume(hp, 1, m.x);
  out.derivative.c2 = scale * in2 / chamberVolume(hp, 2, m.x);

  // eq. (12): cylinder force less seal friction (Coulomb, regularized with
  // tanh, plus viscous). The piston mass m_c is carried by the mechanism as
  // reflected inertia, see hydraulic_force.h.
  out.pressure_force = P1 * A1 - P2 * A2;
  out.friction = hp.coulomb_friction * std::tanh(m.xdot / hp.friction_velocity) +
                 hp.viscous_friction * m.xdot;
  out.force = out.pressure_force - out.friction;
  return out;
}

ActuatorState restState(const HydraulicParams& hp, double load_force) {
  // Closed valve, eqs. (9)–(10): P1 + P2 = P_s, and P1 A1 − P2 A2 = F_load.
  const double A1 = hp.capArea();
  const double A2 = hp.rodArea();
  const double Ps = hp.supply_pressure;
  const double P1 = std::clamp((load_force + Ps * A2) / (A1 + A2), 0.0, Ps);
  ActuatorState s;
  s.c1 = chamberState(hp, P1);
  s.c2 = chamberState(hp, Ps - P1);
  return s;
}

double noLoadSpeed(const HydraulicParams& hp, double u) {
  const double A1 = hp.capArea();
  const double A2 = hp.rodArea();
  const double k = hp.flowGain() * u;
  return k * std::sqrt((A1 * hp.supply_pressure - A2 * hp.tank_pressure) /
                       (A1 * A1 * A1 + A2 * A2 * A2));
}

}  // namespace hoptune::sim
