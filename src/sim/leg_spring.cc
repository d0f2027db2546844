#include "sim/leg_spring.h"

namespace hoptune::sim {

LegSpring::LegSpring(const SimTK::MobilizedBody& b1, const SimTK::Vec3& p1,
                     const SimTK::MobilizedBody& b2, const SimTK::Vec3& p2,
                     const LegParams& params, double rest_length)
    : b1_(b1), b2_(b2), p1_(p1), p2_(p2), params_(params), rest_length_(rest_length) {}

double LegSpring::stretch(const SimTK::State& s) const {
  const SimTK::Vec3 a = b1_.findStationLocationInGround(s, p1_);
  const SimTK::Vec3 b = b2_.findStationLocationInGround(s, p2_);
  return (b - a).norm() - rest_length_;
}

double LegSpring::tension(const SimTK::State& s) const {
  const SimTK::Vec3 a = b1_.findStationLocationInGround(s, p1_);
  const SimTK::Vec3 b = b2_.findStationLocationInGround(s, p2_);
  const SimTK::Vec3 d = b - a;
  const double len = d.norm();
  const SimTK::Vec3 e = d / len;
  const double rate = ~(b2_.findStationVelocityInGround(s, p2_) -
                        b1_.findStationVelocityInGround(s, p1_)) * e;
  const double x = len - rest_length_;
  if (x >= 0) return params_.spring_stiffness * x + params_.spring_damping * rate;
  // Coils closed: a stiff, damped strut that can only push.
  const double push = params_.spring_solid_stiffness * x + params_.spring_solid_damping * rate;
  return std::min(0.0, push);
}

void LegSpring::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                          SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
  const SimTK::Vec3 a = b1_.findStationLocationInGround(s, p1_);
  const SimTK::Vec3 b = b2_.findStationLocationInGround(s, p2_);
  const SimTK::Vec3 e = (b - a) / (b - a).norm();
  const SimTK::Vec3 f = tension(s) * e;  // pulls point 1 towards point 2
  b1_.applyForceToBodyPoint(s, p1_, f, body_forces);
  b2_.applyForceToBodyPoint(s, p2_, -f, body_forces);
}

SimTK::Real LegSpring::calcPotentialEnergy(const SimTK::State& s) const {
  const double x = stretch(s);
  const double k = x >= 0 ? params_.spring_stiffness : params_.spring_solid_stiffness;
  return 0.5 * k * x * x;
}

}  // namespace hoptune::sim
