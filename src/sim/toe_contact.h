#pragma once
/// @file
/// Compliant point contact between Kenken's toe and flat ground (z = 0).
///
/// The paper uses a DADS point–segment contact with Young's modulus,
/// friction and restitution (section 3.1, Haug et al.). Here the normal force
/// is Hunt–Crossley, N = k δ^1.5 (1 + 1.5 c δ̇) with penetration δ and
/// penetration rate δ̇, which dissipates energy in proportion to impact speed
/// (coefficient of restitution e ≈ 1 − c·v for small c·v with this 1.5 c
/// factor, Hunt & Crossley 1975 and Marhefka & Orin 1999), and never pulls. Friction is Coulomb's law
/// regularized as F_t = −μ N v / √(v² + v_s²), so the toe creeps slowly
/// instead of sticking; v_s trades accuracy for integrator steps (see
/// shared/DEPENDENCIES.md).

#include <Simbody.h>

#include "sim/model_params.h"

namespace hoptune::sim {

/// The contact force and kinematics at one instant.
struct ContactSample {
  double penetration = 0.0;  ///< δ, positive into the ground [m].
  double normal = 0.0;       ///< Vertical ground reaction force on the toe [N].
  double tangential = 0.0;   ///< Horizontal ground reaction force on the toe [N].
  double slip_velocity = 0.0;  ///< Horizontal toe velocity [m/s].
  SimTK::Vec3 p_WT{0};       ///< Toe position in W (Simbody axes) [m].
};

class ToeContact : public SimTK::Force::Custom::Implementation {
 public:
  ToeContact(const SimTK::MobilizedBody& foot, const SimTK::Vec3& p_FT,
             const ContactParams& params);

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces,
                 SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;

  /// The contact force at the state's configuration and velocity.
  ContactSample evaluate(const SimTK::State& state) const;
  /// Foot switch as on the robot: closed while N exceeds the threshold.
  bool footSwitch(const SimTK::State& state) const;

 private:
  SimTK::MobilizedBody foot_;
  SimTK::Vec3 p_FT_;
  ContactParams params_;
};

}  // namespace hoptune::sim
