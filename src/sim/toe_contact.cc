#include "sim/toe_contact.h"

#include <algorithm>
#include <cmath>

namespace hoptune::sim {

StictionForce stictionForce(const ContactParams& p, double deflection, double velocity,
                            double normal) {
  StictionForce out;
  const double k = p.tangential_stiffness;
  const double tau = p.tangential_damping / k;
  const double limit = p.friction * std::max(0.0, normal);  // μN
  const double d_max = limit / k;
  const double excess = std::abs(deflection) - d_max;
  out.deflection_rate = velocity;
  if (excess > 0) {
    out.sliding = true;
    out.deflection_rate -= std::copysign(excess, deflection) / tau;
  }
  const double raw = -k * deflection - p.tangential_damping * out.deflection_rate;
  out.force = std::clamp(raw, -limit, limit);
  return out;
}

ToeContact::ToeContact(const SimTK::GeneralForceSubsystem& forces,
                       const SimTK::MobilizedBody& foot, const SimTK::Vec3& p_FT,
                       const ContactParams& params)
    : subsystem_(forces.getMySubsystemIndex()), foot_(foot), p_FT_(p_FT), params_(params) {}

void ToeContact::realizeTopology(SimTK::State& state) const {
  if (params_.friction_model == FrictionModel::kStiction)
    z_ = state.allocateZ(subsystem_, SimTK::Vector(1, 0.0));
}

double ToeContact::deflection(const SimTK::State& state) const {
  if (params_.friction_model != FrictionModel::kStiction) return 0.0;
  return state.getZ(subsystem_)[z_];
}

void ToeContact::setDeflection(SimTK::State& state, double d) const {
  if (params_.friction_model == FrictionModel::kStiction) state.updZ(subsystem_)[z_] = d;
}

ContactSample ToeContact::evaluate(const SimTK::State& state) const {
  ContactSample c;
  c.p_WT = foot_.findStationLocationInGround(state, p_FT_);
  const SimTK::Vec3 v_WT = foot_.findStationVelocityInGround(state, p_FT_);
  c.slip_velocity = v_WT[0];
  c.penetration = groundHeight(c.p_WT[0]) - c.p_WT[1];
  const bool stiction = params_.friction_model == FrictionModel::kStiction;
  if (c.penetration <= 0) {
    // In flight the deflection relaxes to zero (N = 0, no force).
    if (stiction)
      c.deflection_rate = stictionForce(params_, deflection(state), c.slip_velocity, 0).deflection_rate;
    return c;
  }
  const double delta_dot = -v_WT[1];
  // Hunt–Crossley: the damping term scales with the elastic force, so the
  // force is continuous at first contact; it may not pull the toe down.
  const double elastic = params_.stiffness * c.penetration * std::sqrt(c.penetration);
  c.normal = std::max(0.0, elastic * (1.0 + 1.5 * params_.dissipation * delta_dot));
  const double v = v_WT[0];
  if (stiction) {
    const StictionForce f = stictionForce(params_, deflection(state), v, c.normal);
    c.tangential = f.force;
    c.deflection_rate = f.deflection_rate;
  } else {
    c.tangential = -params_.friction * c.normal * v /
                   std::sqrt(v * v + params_.slip_velocity * params_.slip_velocity);
  }
  return c;
}

bool ToeContact::footSwitch(const SimTK::State& state) const {
  return evaluate(state).normal > params_.switch_threshold;
}

void ToeContact::calcForce(const SimTK::State& state,
                           SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                           SimTK::Vector_<SimTK::Vec3>& /*particle_forces*/,
                           SimTK::Vector& /*mobility_forces*/) const {
  const ContactSample c = evaluate(state);
  if (params_.friction_model == FrictionModel::kStiction)
    state.updZDot(subsystem_)[z_] = c.deflection_rate;
  if (c.normal == 0.0 && c.tangential == 0.0) return;
  foot_.applyForceToBodyPoint(state, p_FT_, SimTK::Vec3(c.tangential, c.normal, 0), body_forces);
}

SimTK::Real ToeContact::calcPotentialEnergy(const SimTK::State& state) const {
  // Elastic energy of the Hertzian spring, ∫ k δ^1.5 dδ = 0.4 k δ^2.5.
  const SimTK::Vec3 p = foot_.findStationLocationInGround(state, p_FT_);
  const double delta = groundHeight(p[0]) - p[1];
  if (delta <= 0) return 0;
  double e = 0.4 * params_.stiffness * delta * delta * std::sqrt(delta);
  if (params_.friction_model == FrictionModel::kStiction) {
    // The anchor spring's energy, ½ k d_e², of the deflection it can hold,
    // d_e = min(|d|, μN/k). While the toe sticks the contact's power on
    // the toe is −d/dt(½ k d²) − c v², so the balance is exact up to the
    // damper's loss. Sliding, the held deflection follows μN/k, so a
    // normal force that changes under a sliding toe stores or releases a
    // little energy (at most ½ (μN)²/k, 0.4 J at 500 N): the price of an
    // elastic anchor, as with any bristle model.
    const double d = std::min(std::abs(deflection(state)),
                              params_.friction * evaluate(state).normal / params_.tangential_stiffness);
    e += 0.5 * params_.tangential_stiffness * d * d;
  }
  return e;
}

}  // namespace hoptune::sim
