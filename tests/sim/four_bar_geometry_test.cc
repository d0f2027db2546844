// The controller's four-bar kinematics (src/controller/four_bar.h) against
// the simulator's own multibody kinematics: the robot's controller must see
// the same leg as the plant has.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "controller/four_bar.h"
#include "sim/kenken_model.h"

namespace hoptune::sim {
namespace {

TEST(FourBarGeometryTest, ControllerToeMatchesSimbodyToe) {
  KenkenModel model{ModelParams{}};
  const LegParams& leg = model.params().leg;
  SimTK::State s = model.defaultState();
  std::mt19937_64 rng(7);  // fixed seed: the same configurations every run
  std::uniform_real_distribution<double> hip(leg.hip_min, leg.hip_max);
  std::uniform_real_distribution<double> knee(leg.knee_min, leg.knee_max);
  std::uniform_real_distribution<double> ankle(leg.ankle_min, leg.ankle_max);
  for (int k = 0; k < 200; ++k) {
    Configuration c;
    c.q1 = hip(rng);
    c.q2 = knee(rng);
    c.q3 = ankle(rng);
    c.phi = 0.3 * (k % 7 - 3);  // the body pose must not matter in B
    model.setConfiguration(s, c);
    model.multibodySystem().realize(s, SimTK::Stage::Position);
    const SimTK::Vec2 sim = model.toeInBody(s);
    const controller::PlanarPoint ctl =
        controller::toePositionInBody(c.q1, c.q2, c.q3, leg.shank.length);
    // Both are exact geometry of 0.18 m links: agreement to rounding (1e-12 m).
    EXPECT_NEAR(ctl.x, sim[0], 1e-12);
    EXPECT_NEAR(ctl.z, sim[1], 1e-12);
  }
}

TEST(FourBarGeometryTest, IdealLinkageIsTheSimulatedLegWhenQ3EqualsQ2) {
  KenkenModel model{ModelParams{}};
  const LegParams& leg = model.params().leg;
  SimTK::State s = model.defaultState();
  for (double r : {0.32, 0.40, 0.45, 0.51}) {
    for (double theta : {-0.5, 0.0, 0.3}) {
      const auto q = controller::idealInverseKinematics(controller::VirtualLeg{r, theta},
                                                        leg.shank.length);
      ASSERT_TRUE(q.has_value());
      Configuration c;
      c.q1 = q->q1;
      c.q2 = q->q2;
      c.q3 = q->q2;  // ideal parallel four-bar
      model.setConfiguration(s, c);
      model.multibodySystem().realize(s, SimTK::Stage::Position);
      const SimTK::Vec2 toe = model.toeInBody(s);
      EXPECT_NEAR(std::hypot(toe[0], toe[1]), r, 1e-12);
      EXPECT_NEAR(std::atan2(toe[0], -toe[1]), theta, 1e-12);
      // At q3 = q2 the leg spring is at its rest length: no force.
      EXPECT_NEAR(model.sample(s).spring_force, 0.0, 1e-8);
    }
  }
}

}  // namespace
}  // namespace hoptune::sim
