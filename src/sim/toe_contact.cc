#include "sim/toe_contact.h"

#include <algorithm>
#include <cmath>

namespace hoptune::sim {

ToeContact::ToeContact(const SimTK::MobilizedBody& foot, const SimTK::Vec3& p_FT,
                       const ContactParams& params)
    : foot_(foot), p_FT_(p_FT), params_(params) {}

ContactSample ToeContact::evaluate(const SimTK::State& state) const {
  ContactSample c;
  c.p_WT = foot_.findStationLocationInGround(state, p_FT_);
  const SimTK::Vec3 v_WT = foot_.findStationVelocityInGround(state, p_FT_);
  c.slip_velocity = v_WT[0];
  c.penetration = -c.p_WT[1];
  if (c.penetration <= 0) return c;
  const double delta_dot = -v_WT[1];
  // Hunt–Crossley: the damping term scales with the elastic force, so the
  // force is continuous at first contact; it may not pull the toe down.
  const double elastic = params_.stiffness * c.penetration * std::sqrt(c.penetration);
  c.normal = std::max(0.0, elastic * (1.0 + 1.5 * params_.dissipation * delta_dot));
  const double v = v_WT[0];
  c.tangential =
      -params_.friction * c.normal * v / std::sqrt(v * v + params_.slip_velocity * params_.slip_velocity);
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
  if (c.normal == 0.0 && c.tangential == 0.0) return;
  foot_.applyForceToBodyPoint(state, p_FT_, SimTK::Vec3(c.tangential, c.normal, 0), body_forces);
}

SimTK::Real ToeContact::calcPotentialEnergy(const SimTK::State& state) const {
  // Elastic energy of the Hertzian spring, ∫ k δ^1.5 dδ = 0.4 k δ^2.5.
  const SimTK::Vec3 p = foot_.findStationLocationInGround(state, p_FT_);
  const double delta = -p[1];
  if (delta <= 0) return 0;
  return 0.4 * params_.stiffness * delta * delta * std::sqrt(delta);
}

}  // namespace hoptune::sim
