#pragma once
/// @file
/// Test support: return maps of three textbook gaits with published or
/// analytic Floquet multipliers, simulated with the Dormand–Prince
/// integrator of dormand_prince.h. Each map is a pure function of its input
/// and never throws (return_map.h).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dormand_prince.h"
#include "poincare/return_map.h"

namespace hoptune::poincare::testing {

// ---------------------------------------------------------------------------
/// Rimless wheel on a slope (McGeer 1990; Coleman, Chatterjee & Ruina 1997;
/// the same model as Drake's examples/rimless_wheel). Spokes of length l,
/// 2α between neighbouring spokes, slope γ. θ is the stance spoke's angle
/// from the vertical, positive downhill; in stance θ̈ = (g/l) sin θ
/// (an inverted pendulum, energy conserving) from θ = γ − α until the next
/// spoke touches at θ = γ + α, when θ̇⁺ = θ̇⁻ cos 2α and θ ⇐ γ − α.
/// Section: just after impact; state: θ̇ [rad/s].
struct RimlessWheelParams {
  double alpha = 3.14159265358979323846 / 8;  ///< Half the inter-spoke angle [rad] (Drake's default).
  double slope = 0.08;       ///< γ [rad] (Drake's default).
  double leg_length = 1.0;   ///< l [m] (Drake's default).
  double gravity = 9.81;     ///< g [m/s²].
};

class RimlessWheelMap : public ReturnMap {
 public:
  explicit RimlessWheelMap(const RimlessWheelParams& p = {}) : p_(p) {}
  int dimension() const override { return 1; }
  std::vector<std::string> stateNames() const override { return {"thetadot"}; }
  ::Eigen::VectorXd stateScales() const override { return ::Eigen::VectorXd::Constant(1, 1.0); }
  MapResult apply(const ::Eigen::VectorXd& x) override;

 private:
  RimlessWheelParams p_;
};

/// The steady rolling fixed point just after impact, analytic (energy balance
/// over a step): ω* = cos 2α · sqrt(4 (g/l) sin α sin γ / (1 − cos² 2α)).
double rimlessWheelFixedPoint(const RimlessWheelParams& p);
/// dP/dω at ω*: exactly cos² 2α.
double rimlessWheelMultiplier(const RimlessWheelParams& p);

// ---------------------------------------------------------------------------
/// The simplest walking model: M. Garcia, A. Chatterjee, A. Ruina and
/// M. Coleman, "The simplest walking model: stability, complexity, and
/// scaling", ASME J. Biomech. Eng. 120 (1998) 281–288. Nondimensional, foot
/// mass → 0, slope γ. Stance leg angle θ from the slope normal, swing leg
/// angle φ relative to the stance leg:
///   θ̈ = sin(θ − γ)                                       (eq. 3)
///   φ̈ = θ̈ + θ̇² sin φ − cos(θ − γ) sin φ                  (eq. 3)
/// Heelstrike when φ − 2θ = 0, crossing from below (the swing foot goes from
/// above to below the ground) and only with θ < 0: the crossing from above
/// near mid-stance is foot scuffing, ignored as in the paper. Impact (eq. 4):
///   θ⁺ = −θ⁻, θ̇⁺ = cos 2θ⁻ θ̇⁻, φ⁺ = −2θ⁻, φ̇⁺ = cos 2θ⁻ (1 − cos 2θ⁻) θ̇⁻.
/// Section: just after heelstrike; state (θ, θ̇); then φ = 2θ and
/// φ̇ = (1 − cos 2θ) θ̇. The stride period is in units of sqrt(l/g).
struct SimplestWalkerParams {
  double slope = 0.009;  ///< γ [rad].
};

class SimplestWalkerMap : public ReturnMap {
 public:
  explicit SimplestWalkerMap(const SimplestWalkerParams& p = {}) : p_(p) {}
  int dimension() const override { return 2; }
  std::vector<std::string> stateNames() const override { return {"theta", "thetadot"}; }
  ::Eigen::VectorXd stateScales() const override { return ::Eigen::Vector2d(0.1, 0.1); }
  MapResult apply(const ::Eigen::VectorXd& x) override;
  /// Number of scuffing crossings ignored in the last apply (for tests).
  int lastScuffs() const { return last_scuffs_; }

 private:
  SimplestWalkerParams p_;
  int last_scuffs_ = 0;
};

// ---------------------------------------------------------------------------
/// Spring-loaded inverted pendulum (SLIP) running: a point mass m on a
/// massless linear spring leg (stiffness k, rest length L0), touchdown at a
/// fixed leg angle β from the vertical, no losses; so energy is conserved and
/// the apex-to-apex map has a multiplier exactly 1 along the family of gaits
/// of different energy. Parameters of A. Seyfarth, H. Geyer, M. Günther and
/// R. Blickhan, "A movement criterion for running", J. Biomech. 35 (2002)
/// 649–655 (m = 80 kg, k = 20 kN/m, L0 = 1 m, angle of attack 68° from the
/// horizontal), where this model runs self-stably at moderate speeds.
/// Section: the flight apex (ẏ = 0); state (y, ẋ).
/// Flight is ballistic (closed form); stance is integrated with the foot
/// fixed, from touchdown (y = L0 cos β) to lift-off (leg length back to L0).
struct SlipParams {
  double mass = 80.0;          ///< m [kg].
  double stiffness = 20000.0;  ///< k [N/m].
  double rest_length = 1.0;    ///< L0 [m].
  double touchdown_angle = (90.0 - 68.0) * 3.14159265358979323846 / 180.0;  ///< β from vertical [rad].
  double gravity = 9.81;       ///< g [m/s²].
};

class SlipMap : public ReturnMap {
 public:
  explicit SlipMap(const SlipParams& p = {}) : p_(p) {}
  int dimension() const override { return 2; }
  std::vector<std::string> stateNames() const override { return {"y_apex", "xdot_apex"}; }
  ::Eigen::VectorXd stateScales() const override { return ::Eigen::Vector2d(0.1, 1.0); }
  MapResult apply(const ::Eigen::VectorXd& x) override;
  /// Total energy per unit mass at an apex state [J/kg].
  double specificEnergy(const ::Eigen::VectorXd& x) const;

 private:
  SlipParams p_;
};

}  // namespace hoptune::poincare::testing
