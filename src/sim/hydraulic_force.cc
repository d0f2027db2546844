#include "sim/hydraulic_force.h"

namespace hoptune::sim {

HydraulicForce::HydraulicForce(const SimTK::GeneralForceSubsystem& forces,
                               const SimTK::MobilizedBody& mobod, const HydraulicParams& params,
                               const ActuatorLinkage& linkage)
    : subsystem_(forces.getMySubsystemIndex()),
      mobod_(mobod),
      params_(params),
      linkage_(linkage) {}

void HydraulicForce::realizeTopology(SimTK::State& state) const {
  const ActuatorState rest = restState(params_);
  SimTK::Vector z0(kNumZ);
  z0[0] = rest.spool;
  z0[1] = rest.spool_rate;
  z0[2] = rest.c1;
  z0[3] = rest.c2;
  z0[4] = 0.0;
  z0[5] = 0.0;
  z0_ = state.allocateZ(subsystem_, z0);
  // A new current changes the forces, so it invalidates Stage::Dynamics.
  current_index_ = state.allocateDiscreteVariable(subsystem_, SimTK::Stage::Dynamics,
                                                  new SimTK::Value<SimTK::Real>(0.0));
}

PistonMotion HydraulicForce::pistonMotion(const SimTK::State& state) const {
  PistonMotion m;
  m.x = linkage_.x_margin + linkage_.gain * (mobod_.getOneQ(state, 0) - linkage_.q_retracted);
  m.xdot = linkage_.gain * mobod_.getOneU(state, 0);
  return m;
}

ActuatorState HydraulicForce::actuatorState(const SimTK::State& state) const {
  const SimTK::Vector& z = state.getZ(subsystem_);
  return ActuatorState{z[z0_], z[z0_ + 1], z[z0_ + 2], z[z0_ + 3]};
}

void HydraulicForce::setActuatorState(SimTK::State& state, const ActuatorState& s) const {
  SimTK::Vector& z = state.updZ(subsystem_);
  z[z0_] = s.spool;
  z[z0_ + 1] = s.spool_rate;
  z[z0_ + 2] = s.c1;
  z[z0_ + 3] = s.c2;
}

double HydraulicForce::supplyEnergy(const SimTK::State& state) const {
  return state.getZ(subsystem_)[z0_ + 4] * kEnergyScale;
}

double HydraulicForce::pistonWork(const SimTK::State& state) const {
  return state.getZ(subsystem_)[z0_ + 5] * kEnergyScale;
}

void HydraulicForce::resetEnergy(SimTK::State& state) const {
  SimTK::Vector& z = state.updZ(subsystem_);
  z[z0_ + 4] = 0.0;
  z[z0_ + 5] = 0.0;
}

double HydraulicForce::current(const SimTK::State& state) const {
  return SimTK::Value<SimTK::Real>::downcast(state.getDiscreteVariable(subsystem_, current_index_));
}

void HydraulicForce::setCurrent(SimTK::State& state, double current) const {
  SimTK::Value<SimTK::Real>::updDowncast(state.updDiscreteVariable(subsystem_, current_index_)) =
      current;
}

ActuatorOutput HydraulicForce::evaluate(const SimTK::State& state) const {
  return evaluateActuator(params_, actuatorState(state), current(state), pistonMotion(state));
}

void HydraulicForce::calcForce(const SimTK::State& state,
                               SimTK::Vector_<SimTK::SpatialVec>& /*body_forces*/,
                               SimTK::Vector_<SimTK::Vec3>& /*particle_forces*/,
                               SimTK::Vector& mobility_forces) const {
  const PistonMotion motion = pistonMotion(state);
  const ActuatorOutput out = evaluateActuator(params_, actuatorState(state), current(state), motion);
  mobod_.applyOneMobilityForce(state, 0, linkage_.gain * out.force, mobility_forces);

  SimTK::Vector& zdot = state.updZDot(subsystem_);
  zdot[z0_] = out.derivative.spool;
  zdot[z0_ + 1] = out.derivative.spool_rate;
  zdot[z0_ + 2] = out.derivative.c1;
  zdot[z0_ + 3] = out.derivative.c2;
  zdot[z0_ + 4] = out.supply_power / kEnergyScale;
  zdot[z0_ + 5] = out.force * motion.xdot / kEnergyScale;
}

}  // namespace hoptune::sim
