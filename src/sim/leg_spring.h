#pragma once
/// @file
/// Kenken's leg spring: two tension coil springs in parallel from the thigh
/// to the heel (paper section 2.1, Table 1: 10000 N/m each).
///
/// A tension spring wound with closed coils has its free length at its solid
/// length, so it pulls when stretched and becomes a stiff strut when pushed.
/// That is what lets it act as "a member of the parallel four-bar linkage"
/// in flight (paper, section 2.1, effect 2): the foot is held parallel to the
/// thigh instead of swinging freely. The solid spring is modelled as a stiff
/// one-sided spring with damping, so the foot's return to the linkage at
/// lift-off is an impact that loses energy.

#include <Simbody.h>

#include "sim/model_params.h"

namespace hoptune::sim {

class LegSpring : public SimTK::Force::Custom::Implementation {
 public:
  LegSpring(const SimTK::MobilizedBody& b1, const SimTK::Vec3& p1, const SimTK::MobilizedBody& b2,
            const SimTK::Vec3& p2, const LegParams& params, double rest_length);

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces,
                 SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;

  /// Tension (positive) or compression (negative) along the spring [N].
  double tension(const SimTK::State& state) const;
  /// Current length minus rest length [m].
  double stretch(const SimTK::State& state) const;

 private:
  SimTK::MobilizedBody b1_, b2_;
  SimTK::Vec3 p1_, p2_;
  LegParams params_;
  double rest_length_;
};

}  // namespace hoptune::sim
