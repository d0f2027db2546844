// Tests of the test-support integrator (dormand_prince.h): the validation
// tests rely on its accuracy and on its event location.
#include "dormand_prince.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hoptune::poincare::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ẍ = −x from (1, 0): x = cos t.
const Rhs kOscillator = [](double, const State& y, State& dy) {
  dy.resize(2);
  dy[0] = y[1];
  dy[1] = -y[0];
};

State start() {
  State y(2);
  y << 1.0, 0.0;
  return y;
}

TEST(DormandPrinceTest, LocatesQuarterPeriodEvent) {
  const std::vector<Guard> guards{{"x=0", [](double, const State& y) { return y[0]; }, -1, {}}};
  const EventResult e = integrateToEvent(kOscillator, 0.0, start(), 10.0, guards);
  ASSERT_TRUE(e.ok) << e.failure;
  // Tolerance: rtol = atol = 1e-12 per step over ~100 steps, plus event
  // location to a few ulps: 1e-11 on a quantity of order 1.
  EXPECT_NEAR(e.t, kPi / 2, 1e-11);
  EXPECT_NEAR(e.y[0], 0.0, 1e-11);
  EXPECT_NEAR(e.y[1], -1.0, 1e-11);
}

TEST(DormandPrinceTest, DirectionAndAcceptSelectTheCrossing) {
  // x = cos t crosses 0 falling at π/2 and rising at 3π/2.
  const std::vector<Guard> rising{{"x=0 up", [](double, const State& y) { return y[0]; }, +1, {}}};
  const EventResult up = integrateToEvent(kOscillator, 0.0, start(), 10.0, rising);
  ASSERT_TRUE(up.ok) << up.failure;
  EXPECT_NEAR(up.t, 3 * kPi / 2, 1e-11);

  // Either direction, accepted only after t > π: the second crossing.
  const std::vector<Guard> late{{"x=0 late", [](double, const State& y) { return y[0]; }, 0,
                                 [](double t, const State&) { return t > kPi; }}};
  const EventResult e = integrateToEvent(kOscillator, 0.0, start(), 10.0, late);
  ASSERT_TRUE(e.ok) << e.failure;
  EXPECT_NEAR(e.t, 3 * kPi / 2, 1e-11);
}

TEST(DormandPrinceTest, ReportsTimeLimit) {
  const std::vector<Guard> never{{"never", [](double, const State&) { return 1.0; }, 0, {}}};
  const EventResult e = integrateToEvent(kOscillator, 0.0, start(), 2.0, never);
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.failure.find("no event"), std::string::npos);
  // Energy (x² + ẋ²)/2 is conserved to the integrator accuracy.
  EXPECT_NEAR(e.y.squaredNorm(), 1.0, 1e-11);
}

}  // namespace
}  // namespace hoptune::poincare::testing
