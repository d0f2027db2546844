#pragma once
/// @file
/// Kinematics of Kenken's three-link leg and of its "virtual leg", the
/// straight line from the hip H to the toe T.
///
/// Reference: S.-H. Hyon, T. Emura and T. Mita, "Dynamics-based control of a
/// one-legged hopping robot", section 2.1 (the parallel four-bar linkage of
/// thigh, shank, foot and leg spring; Table 1 gives l = 0.18 m) and
/// section 4.3 (the flight controller tracks (r, θ) through the inverse
/// kinematics of that linkage, eqs. (21)–(22)).
///
/// Signs and frames are those of docs/conventions.md: absolute link angles
/// are measured counter-clockwise from −z_B, a link at absolute angle a points
/// along (sin a, −cos a) in (x_B, z_B), and
///   thigh a1 = −q1,  shank a2 = a1 + q2,  foot a3 = a2 − q3.
/// All three links have the same length l; l is a parameter
/// here, never a constant.
///
/// Two models are offered:
///  - the *ideal* parallel four-bar, q3 = q2 (leg spring at rest, flight), in
///    closed form both ways:
///      r = l √(5 + 4 cos q2),   θ = −q1 + atan2(sin q2, 2 + cos q2);
///    its inverse picks the flexed-knee branch q2 = −acos((r²/l² − 5)/4) ≤ 0;
///  - the *general* forward kinematics from the three measured angles, which
///    is how the robot measures its actual r and θ when the spring stretches
///    and q3 ≠ q2.

#include <optional>

namespace hoptune::controller {

/// Virtual leg hip→toe in the body frame B.
struct VirtualLeg {
  double r = 0.0;      ///< Distance hip→toe [m].
  double theta = 0.0;  ///< Angle from −z_B, positive puts the toe ahead [rad].
};

/// The two actuated joint angles of the leg.
struct LegJoints {
  double q1 = 0.0;  ///< Hip angle, positive = extension [rad].
  double q2 = 0.0;  ///< Knee angle, negative = flexed [rad].
};

/// A point in the sagittal plane of B, components (x_B, z_B) [m].
struct PlanarPoint {
  double x = 0.0;
  double z = 0.0;
};

/// Shortest virtual leg of the ideal four-bar, l (knee fully folded,
/// q2 = −π) [m].
double minReach(double link_length);

/// Longest virtual leg of the ideal four-bar, 3 l (straight leg, q2 = 0) [m].
double maxReach(double link_length);

/// Ideal four-bar forward kinematics (q3 = q2): (q1, q2) → (r, θ).
VirtualLeg idealForwardKinematics(const LegJoints& q, double link_length);

/// Ideal four-bar inverse kinematics: (r, θ) → (q1, q2) on the flexed-knee
/// branch q2 ∈ [−π, 0]. Empty when r is outside [minReach, maxReach], when
/// link_length is not positive, or when an input is not finite.
std::optional<LegJoints> idealInverseKinematics(const VirtualLeg& leg,
                                                double link_length);

/// General forward kinematics: toe position p_BT from the three measured
/// joint angles, each link contributing l (sin a, −cos a).
PlanarPoint toePositionInBody(double q1, double q2, double q3,
                              double link_length);

/// Virtual leg (r, θ) of a toe position p_BT: r = |p_BT|,
/// θ = atan2(x_B, −z_B) ∈ (−π, π].
VirtualLeg virtualLegFromToe(const PlanarPoint& p_BT);

/// Measured virtual leg from the three measured joint angles (general FK,
/// valid whatever q3 is).
VirtualLeg measuredVirtualLeg(double q1, double q2, double q3,
                              double link_length);

}  // namespace hoptune::controller
