#pragma once
/// @file
/// The electro-hydraulic servo-actuator of Kenken as a pure function: given
/// the actuator's own states, the valve current and the piston motion, it
/// returns the cylinder force and the time derivatives of the states.
///
/// Reference: Hyon, Emura & Mita (2003), section 3.2, eqs. (1)–(14). The
/// paper writes the cylinder with a single load pressure P_L and assumes
/// P1 + P2 = P_s (eqs. (9)–(11)). That assumption is what lets a load
/// pressure run away to impossible values, so here each chamber has its own
/// continuity equation (eqs. (3)–(5) applied per chamber, as in eq. (6)) and
/// its own valve land, and what bounds the pressure physically is modelled:
/// the supply and tank behind the orifices, a relief valve, and cavitation at
/// vapour pressure. For a symmetric cylinder with P1 + P2 = P_s this reduces
/// to eqs. (2) and (11).
///
/// No Simbody here: src/sim/hydraulic_force.h wraps this function into a
/// SimTK::Force whose Z states the Simbody integrator advances together with
/// the multibody states.

#include "sim/model_params.h"

namespace hoptune::sim {

/// The actuator's continuous states, scaled to be of order one so that the
/// integrator's absolute error control treats them sensibly.
///
/// Each chamber's state c obeys eq. (5) in the form dc/dt = β_e Q_net /
/// (P_s V), Q_net the net oil inflow less the chamber's growth, and gives the
/// pressure P = P_v + P_k softplus(c P_s / P_k) (chamberPressure()). When
/// compressed, P ≈ P_v + c P_s, so c ≈ P/P_s over the working range and the
/// effective bulk modulus is β_e; it falls smoothly to zero over about P_k
/// near vapour pressure (entrained air), and once a vapour cavity opens c
/// goes negative in proportion to the cavity's volume, β_e c V / P_s, while P
/// stays at the vapour pressure. A pressure state would instead encode a
/// cavity in an exponentially small P − P_v, below any integrator's
/// resolution.
struct ActuatorState {
  double spool = 0.0;       ///< Filtered current / rated current [-].
  double spool_rate = 0.0;  ///< d(spool)/dt / ω_n [-].
  double c1 = 0.0;          ///< Cap-end chamber state, ≈ P1/P_s when compressed [-].
  double c2 = 0.0;          ///< Rod-end chamber state, ≈ P2/P_s when compressed [-].
};

/// Piston motion imposed by the mechanism.
struct PistonMotion {
  double x = 0.0;     ///< Extension from full retraction [m], nominally [0, stroke].
  double xdot = 0.0;  ///< Extension rate [m/s].
};

/// Everything the actuator computes in one evaluation.
struct ActuatorOutput {
  ActuatorState derivative;  ///< d/dt of the scaled states [1/s].
  double force = 0.0;        ///< Net force on the load, P1 A1 − P2 A2 − F_f [N].
  double pressure_force = 0.0;  ///< P1 A1 − P2 A2, eq. (12) right side [N].
  double friction = 0.0;     ///< Seal friction F_f opposing ẋ [N].
  double opening = 0.0;      ///< Valve opening u = sat(spool) ∈ [−1, 1] [-].
  double P1 = 0.0, P2 = 0.0;  ///< Chamber pressures, gauge [Pa].
  double Q1 = 0.0;           ///< Valve flow into chamber 1 [m³/s].
  double Q2 = 0.0;           ///< Valve flow into chamber 2 [m³/s].
  double Q_supply = 0.0;     ///< Flow drawn from the supply [m³/s].
  double Q_relief = 0.0;     ///< Flow through both relief valves [m³/s].
  double supply_power = 0.0;  ///< P_s · Q_supply [W].
};

/// Evaluates the actuator for valve current `current` [A].
ActuatorOutput evaluateActuator(const HydraulicParams& hp, const ActuatorState& s,
                                double current, const PistonMotion& m);

/// Chamber pressure [Pa] for the chamber state c.
double chamberPressure(const HydraulicParams& hp, double c);
/// The chamber state that gives pressure P [Pa] (above vapour pressure).
double chamberState(const HydraulicParams& hp, double P);

/// Initial state: valve centred, both chambers at the pressures that hold the
/// piston in force balance with `load_force` [N] (positive resists
/// extension) at the rest pressures of a closed, critically-centred valve.
ActuatorState restState(const HydraulicParams& hp, double load_force = 0.0);

/// Analytic steady no-load extension speed at valve opening u ∈ (0, 1] with
/// no friction and no leakage, from the orifice law: with P1 = P_s − (A1 v /
/// K_v u)² and P2 = P_t + (A2 v / K_v u)² and P1 A1 = P2 A2,
/// v = K_v u √(A1 (P_s − P_t·A2/A1) / (A1³ + A2³)). [m/s]
double noLoadSpeed(const HydraulicParams& hp, double u);

/// Signed, regularized square root used by the orifice law:
/// Δp / (Δp² + δ²)^(1/4), which tends to sign(Δp)√|Δp| for |Δp| ≫ δ and has a
/// finite slope at Δp = 0.
double signedSqrt(double dp, double delta);

}  // namespace hoptune::sim
