#include "controller/rate_estimator.h"

#include <cmath>

namespace hoptune::controller {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

// One channel: backward difference, then the first-order low-pass.
double filteredRate(double position, double previous_position,
                    double previous_rate, double sample_period, double pole) {
  const double difference = (position - previous_position) / sample_period;
  return pole * previous_rate + (1.0 - pole) * difference;
}

}  // namespace

double lowPassPole(double cutoff_frequency, double sample_period) {
  return std::exp(-kTwoPi * cutoff_frequency * sample_period);
}

void updateRates(const SensorReading& reading, double sample_period,
                 double cutoff_frequency, RateEstimatorState& state) {
  const SensorChannels now{reading.x,  reading.z,  reading.phi,
                           reading.q1, reading.q2, reading.q3};
  if (!state.initialized) {
    state.initialized = true;
    state.previous = now;
    state.rate = SensorChannels{};
    return;
  }
  const double a = lowPassPole(cutoff_frequency, sample_period);
  const SensorChannels& p = state.previous;
  SensorChannels& v = state.rate;
  v.x = filteredRate(now.x, p.x, v.x, sample_period, a);
  v.z = filteredRate(now.z, p.z, v.z, sample_period, a);
  v.phi = filteredRate(now.phi, p.phi, v.phi, sample_period, a);
  v.q1 = filteredRate(now.q1, p.q1, v.q1, sample_period, a);
  v.q2 = filteredRate(now.q2, p.q2, v.q2, sample_period, a);
  v.q3 = filteredRate(now.q3, p.q3, v.q3, sample_period, a);
  state.previous = now;
}

}  // namespace hoptune::controller
