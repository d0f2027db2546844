#include "controller/four_bar.h"

#include <cmath>

namespace hoptune::controller {

double minReach(double link_length) { return link_length; }

double maxReach(double link_length) { return 3.0 * link_length; }

VirtualLeg idealForwardKinematics(const LegJoints& q, double link_length) {
  // With q3 = q2 the foot is parallel to the thigh, so the toe is at
  // 2 l u(a1) + l u(a2) and |2 u(a1) + u(a2)|² = 5 + 4 cos(a2 − a1).
  VirtualLeg leg;
  leg.r = link_length * std::sqrt(5.0 + 4.0 * std::cos(q.q2));
  leg.theta = -q.q1 + std::atan2(std::sin(q.q2), 2.0 + std::cos(q.q2));
  return leg;
}

std::optional<LegJoints> idealInverseKinematics(const VirtualLeg& leg,
                                                double link_length) {
  if (!std::isfinite(leg.r) || !std::isfinite(leg.theta) ||
      !std::isfinite(link_length) || !(link_length > 0.0)) {
    return std::nullopt;
  }
  if (leg.r < minReach(link_length) || leg.r > maxReach(link_length)) {
    return std::nullopt;
  }
  const double rho = leg.r / link_length;
  // cos q2 = (r²/l² − 5)/4; the reach test above keeps it in [−1, 1] up to
  // rounding, which the clamp absorbs.
  double c = (rho * rho - 5.0) / 4.0;
  c = c < -1.0 ? -1.0 : (c > 1.0 ? 1.0 : c);
  LegJoints q;
  q.q2 = -std::acos(c);  // flexed-knee branch, q2 ≤ 0
  q.q1 = -leg.theta + std::atan2(std::sin(q.q2), 2.0 + std::cos(q.q2));
  return q;
}

PlanarPoint toePositionInBody(double q1, double q2, double q3,
                              double link_length) {
  const double a1 = -q1;      // thigh
  const double a2 = a1 + q2;  // shank
  const double a3 = a2 - q3;  // foot
  PlanarPoint p_BT;
  p_BT.x = link_length * (std::sin(a1) + std::sin(a2) + std::sin(a3));
  p_BT.z = -link_length * (std::cos(a1) + std::cos(a2) + std::cos(a3));
  return p_BT;
}

VirtualLeg virtualLegFromToe(const PlanarPoint& p_BT) {
  VirtualLeg leg;
  leg.r = std::hypot(p_BT.x, p_BT.z);
  leg.theta = std::atan2(p_BT.x, -p_BT.z);
  return leg;
}

VirtualLeg measuredVirtualLeg(double q1, double q2, double q3,
                              double link_length) {
  return virtualLegFromToe(toePositionInBody(q1, q2, q3, link_length));
}

}  // namespace hoptune::controller
