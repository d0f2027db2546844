#pragma once
/// @file
/// Compliant point contact between Kenken's toe and the ground: flat at
/// z = 0, or with the steps of a run's ground-step disturbances
/// (sim/disturbance.h), the penetration then measured from the ground
/// height under the toe.
///
/// The paper uses a DADS point–segment contact with Young's modulus,
/// friction and restitution (section 3.1, Haug et al.). Here the normal force
/// is Hunt–Crossley, N = k δ^1.5 (1 + 1.5 c δ̇) with penetration δ and
/// penetration rate δ̇, which dissipates energy in proportion to impact speed
/// (coefficient of restitution e ≈ 1 − c·v for small c·v with this 1.5 c
/// factor, Hunt & Crossley 1975 and Marhefka & Orin 1999), and never pulls.
///
/// Friction is one of two models (contact.friction_model):
///  - regularized: Coulomb's law smoothed as F_t = −μ N v / √(v² + v_s²).
///    The toe creeps instead of sticking, and in stance the law is a damper
///    of μN/v_s ≈ 20 000 N·s/m on the 0.43 kg foot, which caps an explicit
///    step near 60 µs.
///  - stiction: an elastic anchor. The toe is tied to an anchor point on the
///    ground by a spring k_t and damper c_t; the toe's deflection from the
///    anchor, d, is a state. While the spring force is below μN the anchor
///    holds (ḋ = v, the toe sticks up to a deflection of μN/k_t); beyond
///    it the anchor slides after the toe, ḋ = v − (|d| − μN/k_t) sign(d)/τ
///    with τ = c_t/k_t, and the force is capped at μN. Out of contact N = 0,
///    so the deflection relaxes to zero with the same τ. Nothing in it is
///    stiffer than the robot's own modes. In the spirit of Simbody's later
///    ExponentialSpringForce (an elastic anchor) and of bristle models such
///    as LuGre (Canudas de Wit et al. 1995).

#include <Simbody.h>

#include <utility>

#include <vector>

#include "sim/disturbance.h"
#include "sim/model_params.h"

namespace hoptune::sim {

/// The contact force and kinematics at one instant.
struct ContactSample {
  double penetration = 0.0;  ///< δ, positive into the ground [m].
  double normal = 0.0;       ///< Vertical ground reaction force on the toe [N].
  double tangential = 0.0;   ///< Horizontal ground reaction force on the toe [N].
  double slip_velocity = 0.0;  ///< Horizontal toe velocity [m/s].
  double deflection_rate = 0.0;  ///< ḋ of the stiction deflection [m/s].
  SimTK::Vec3 p_WT{0};       ///< Toe position in W (Simbody axes) [m].
};

/// The stiction law at one instant, without the multibody model: the
/// tangential force on the toe and the deflection's rate, from the
/// deflection d [m], the toe's horizontal velocity v [m/s] and the normal
/// force N [N].
struct StictionForce {
  double force = 0;           ///< Tangential force on the toe [N], |force| ≤ μN.
  double deflection_rate = 0;  ///< ḋ [m/s].
  bool sliding = false;       ///< The anchor is sliding (|d| beyond μN/k_t).
};
StictionForce stictionForce(const ContactParams& p, double deflection, double velocity,
                            double normal);

class ToeContact : public SimTK::Force::Custom::Implementation {
 public:
  /// `forces` is the subsystem the force is added to; with the stiction
  /// model the deflection state is allocated in it.
  ToeContact(const SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& foot,
             const SimTK::Vec3& p_FT, const ContactParams& params);

  void realizeTopology(SimTK::State& state) const override;

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces,
                 SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;

  /// The contact force at the state's configuration and velocity.
  ContactSample evaluate(const SimTK::State& state) const;
  /// Foot switch as on the robot: closed while N exceeds the threshold.
  bool footSwitch(const SimTK::State& state) const;

  /// The stiction deflection d [m] (0 with the regularized model).
  double deflection(const SimTK::State& state) const;
  void setDeflection(SimTK::State& state, double d) const;

  /// The ground steps of the current run (empty: flat ground). Set by the
  /// run before it integrates (sim/simulation.h); like the sampler's source,
  /// per run and per model, and the model belongs to one thread.
  void setGround(std::vector<GroundStep> steps) const { ground_ = std::move(steps); }
  const std::vector<GroundStep>& ground() const { return ground_; }
  /// The ground height at `x` [m].
  double groundHeight(double x) const { return sim::groundHeight(ground_, x); }

 private:
  SimTK::SubsystemIndex subsystem_;
  mutable SimTK::ZIndex z_;  // allocated in realizeTopology()
  SimTK::MobilizedBody foot_;
  SimTK::Vec3 p_FT_;
  ContactParams params_;
  mutable std::vector<GroundStep> ground_;
};

}  // namespace hoptune::sim
