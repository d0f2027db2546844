#include "controller/rate_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

namespace hoptune::controller {
namespace {

constexpr double kPi = 3.141592653589793238462643383279;
constexpr double kT = 0.0005;   // the paper's 0.5 ms sample period [s]
constexpr double kFc = 50.0;    // cut-off used by the default FsmParams [Hz]

SensorReading sampleOfRamp(int k, double slope) {
  SensorReading s;
  s.t = k * kT;
  s.x = slope * s.t;
  return s;
}

TEST(controller_rate_estimator, PoleIsExactDiscretization) {
  EXPECT_DOUBLE_EQ(lowPassPole(kFc, kT), std::exp(-2.0 * kPi * kFc * kT));
  EXPECT_DOUBLE_EQ(lowPassPole(0.0, kT), 1.0);
}

TEST(controller_rate_estimator, FirstSampleStoresPositionsAndZeroRates) {
  RateEstimatorState state;
  SensorReading s;
  s.x = 1.0;
  s.z = 0.5;
  s.phi = -0.1;
  s.q1 = 0.2;
  s.q2 = -1.0;
  s.q3 = -1.1;
  updateRates(s, kT, kFc, state);
  EXPECT_TRUE(state.initialized);
  EXPECT_EQ(state.previous.x, 1.0);
  EXPECT_EQ(state.previous.q3, -1.1);
  EXPECT_EQ(state.rate.x, 0.0);
  EXPECT_EQ(state.rate.z, 0.0);
  EXPECT_EQ(state.rate.q3, 0.0);
}

TEST(controller_rate_estimator, RampRateFollowsExactStepResponse) {
  // A ramp of slope s gives d_k = s exactly, so v_k = s (1 − a^k) after k
  // updates. The only error is the cancellation in y_k − y_{k−1}: about
  // eps · |y| / T = 2.2e-16 · s · k, i.e. < 1e-12 s for k ≤ 2000; 1e-10 · s
  // leaves margin.
  const double slope = 1.3;  // m/s, a forward speed near ẋ_d
  const double a = lowPassPole(kFc, kT);
  RateEstimatorState state;
  updateRates(sampleOfRamp(0, slope), kT, kFc, state);
  for (int k = 1; k <= 2000; ++k) {
    updateRates(sampleOfRamp(k, slope), kT, kFc, state);
    EXPECT_NEAR(state.rate.x, slope * (1.0 - std::pow(a, k)), 1e-10 * slope)
        << "k=" << k;
  }
  // Steady state: no lag on a ramp (DC gain 1).
  EXPECT_NEAR(state.rate.x, slope, 1e-10 * slope);
}

TEST(controller_rate_estimator, SineMatchesAnalyticFrequencyResponse) {
  // Steady state of G(z) = (1 − a)(1 − z⁻¹) / (T (1 − a z⁻¹)) at
  // z = e^{jωT}: v_k = A |G| sin(ω t_k + arg G). The start-up transient
  // decays like a^k (a ≈ 0.855, a^3000 < 1e-200), so after 3000 samples the
  // only error is rounding, ~1e-13 · Aω; 1e-9 · Aω is a safe bound.
  const double amplitude = 0.2;  // rad, a pitch oscillation
  const double f = 5.0;          // Hz, about a stance-scale frequency
  const double w = 2.0 * kPi * f;
  const double a = lowPassPole(kFc, kT);
  const std::complex<double> z_inv = std::polar(1.0, -w * kT);
  const std::complex<double> g =
      (1.0 - a) * (1.0 - z_inv) / (kT * (1.0 - a * z_inv));
  RateEstimatorState state;
  for (int k = 0; k <= 4000; ++k) {
    SensorReading s;
    s.t = k * kT;
    s.phi = amplitude * std::sin(w * s.t);
    updateRates(s, kT, kFc, state);
    if (k >= 3000) {
      const double expected =
          amplitude * std::abs(g) * std::sin(w * s.t + std::arg(g));
      ASSERT_NEAR(state.rate.phi, expected, 1e-9 * amplitude * w) << "k=" << k;
    }
  }
  // At 5 Hz ≪ f_c the chain is close to d/dt delayed by τ = 1/(2π f_c):
  // gain within 1 % of ω (the first-order roll-off is 1/√(1 + (f/f_c)²),
  // 0.5 % here) and phase lag within 5 % of ω τ.
  const double tau = 1.0 / (2.0 * kPi * kFc);
  EXPECT_NEAR(std::abs(g) / w, 1.0, 0.01);
  const double lag = kPi / 2.0 - std::arg(g);  // d/dt leads by π/2
  EXPECT_NEAR(lag, w * tau, 0.05 * w * tau);
}

TEST(controller_rate_estimator, ChannelsAreIndependent) {
  // Six different slopes; each channel must converge to its own one
  // (same rounding bound as the ramp test).
  const double slopes[6] = {1.0, -0.5, 0.25, 2.0, -3.0, 4.0};
  RateEstimatorState state;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * kT;
    SensorReading s;
    s.t = t;
    s.x = slopes[0] * t;
    s.z = 0.5 + slopes[1] * t;
    s.phi = slopes[2] * t;
    s.q1 = slopes[3] * t;
    s.q2 = -1.0 + slopes[4] * t;
    s.q3 = -1.0 + slopes[5] * t;
    updateRates(s, kT, kFc, state);
  }
  EXPECT_NEAR(state.rate.x, slopes[0], 1e-10 * 4.0);
  EXPECT_NEAR(state.rate.z, slopes[1], 1e-10 * 4.0);
  EXPECT_NEAR(state.rate.phi, slopes[2], 1e-10 * 4.0);
  EXPECT_NEAR(state.rate.q1, slopes[3], 1e-10 * 4.0);
  EXPECT_NEAR(state.rate.q2, slopes[4], 1e-10 * 4.0);
  EXPECT_NEAR(state.rate.q3, slopes[5], 1e-10 * 4.0);
}

TEST(controller_rate_estimator, HigherCutoffSettlesFaster) {
  // After 10 samples of a unit ramp the error is a^10 — smaller for a
  // higher cut-off (property; exact values are checked above).
  RateEstimatorState slow, fast;
  for (int k = 0; k <= 10; ++k) {
    updateRates(sampleOfRamp(k, 1.0), kT, 20.0, slow);
    updateRates(sampleOfRamp(k, 1.0), kT, 200.0, fast);
  }
  EXPECT_LT(1.0 - fast.rate.x, 1.0 - slow.rate.x);
}

}  // namespace
}  // namespace hoptune::controller
