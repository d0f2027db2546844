#pragma once
/// @file
/// A SimTK force element that drives one mobility of a MobilizedBody through
/// the hydraulic servo-actuator of hydraulic_actuator.h.
///
/// The actuator's four states (valve spool, spool rate, two chamber
/// pressures) and the supply energy it has drawn are Z states of the force
/// subsystem, so Simbody's error-controlled integrator advances them together
/// with the multibody states: there is no separate fixed-step loop. The valve
/// current is a discrete variable written by the sampled controller and held
/// between samples (zero-order hold).
///
/// The piston is tied to the mobility q by a constant moment arm:
/// x = x_margin + gain·(q − q_retracted), and the generalized force is
/// τ = gain·F. For a revolute joint the gain is the moment arm (Table 1:
/// 0.06 m); for a prismatic test rig it is 1. The piston mass is not a body
/// of its own: the model adds m_c·gain² to the driven body's inertia.

#include <Simbody.h>

#include "sim/hydraulic_actuator.h"

namespace hoptune::sim {

/// How the piston is tied to the driven mobility.
struct ActuatorLinkage {
  double gain = 0.06;         ///< dx/dq [m/rad] or [-] for a slider.
  double q_retracted = 0.0;   ///< q at which x = x_margin [rad] or [m].
  double x_margin = 0.005;    ///< Piston travel left at q_retracted [m].
};

class HydraulicForce : public SimTK::Force::Custom::Implementation {
 public:
  /// Number of Z states per actuator: spool, spool rate, p1, p2, and two
  /// energy integrals (supply energy, piston work).
  static constexpr int kNumZ = 6;
  /// Scale of the energy states [J]: a Z state holds energy / kEnergyScale.
  static constexpr double kEnergyScale = 1000.0;

  HydraulicForce(const SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& mobod,
                 const HydraulicParams& params, const ActuatorLinkage& linkage);

  // SimTK::Force::Custom::Implementation
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces,
                 SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  void realizeTopology(SimTK::State& state) const override;

  /// Full evaluation at the state's current configuration and velocity.
  ActuatorOutput evaluate(const SimTK::State& state) const;
  PistonMotion pistonMotion(const SimTK::State& state) const;

  double current(const SimTK::State& state) const;
  void setCurrent(SimTK::State& state, double current) const;

  ActuatorState actuatorState(const SimTK::State& state) const;
  void setActuatorState(SimTK::State& state, const ActuatorState& s) const;
  /// Energy drawn from the supply since t = 0, ∫ P_s Q_s dt [J].
  double supplyEnergy(const SimTK::State& state) const;
  /// Work done on the mechanism since t = 0, ∫ F ẋ dt [J].
  double pistonWork(const SimTK::State& state) const;
  /// Resets both energy integrals to zero.
  void resetEnergy(SimTK::State& state) const;

  const HydraulicParams& params() const { return params_; }
  const ActuatorLinkage& linkage() const { return linkage_; }

 private:
  SimTK::SubsystemIndex subsystem_;
  SimTK::MobilizedBody mobod_;
  HydraulicParams params_;
  ActuatorLinkage linkage_;
  // Allocated in realizeTopology(), which is const by Simbody's design.
  mutable SimTK::ZIndex z0_;
  mutable SimTK::DiscreteVariableIndex current_index_;
};

}  // namespace hoptune::sim
