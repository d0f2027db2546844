#pragma once
/// @file
/// Rates of the six encoder channels from their positions alone.
///
/// The robot has no velocity sensors (controller_io.h); the controller needs
/// ẋ (eqs. (17)–(18)), ż (the `ext_max` event) and q̇3 (the `bottom` event).
/// Each channel y is differenced and low-pass filtered:
///
///   d_k = (y_k − y_{k−1}) / T                      backward difference
///   v_k = a v_{k−1} + (1 − a) d_k,  a = exp(−2π f_c T)
///
/// The filter is the exact (zero-order-hold) discretization of the first-order
/// lag τ v̇ = d − v with τ = 1/(2π f_c): d is constant over each sample, so
/// the recursion is exact, not an approximation such as Tustin. Its DC gain
/// is 1, so a ramp of slope s gives v_k → s exactly, with the error
/// s a^k decaying geometrically. The whole chain is
///   G(z) = (1 − a)(1 − z⁻¹) / (T (1 − a z⁻¹)),
/// and at low frequency it delays the true rate by about τ (T/2 from the
/// difference, τ − T/2 from the filter).
///
/// T is the fixed sample period of the controller (the paper's 0.5 ms timer),
/// not the difference of time stamps: the robot's timer is periodic, and the
/// controller treats a non-increasing time stamp as a fault.
///
/// The filter memory is a plain struct owned by the caller (part of FsmState).

#include "controller/controller_io.h"

namespace hoptune::controller {

/// One value per encoder channel of SensorReading.
struct SensorChannels {
  double x = 0.0;    ///< Horizontal hip position channel [m or m/s].
  double z = 0.0;    ///< Hip height channel [m or m/s].
  double phi = 0.0;  ///< Body pitch channel [rad or rad/s].
  double q1 = 0.0;   ///< Hip joint channel [rad or rad/s].
  double q2 = 0.0;   ///< Knee joint channel [rad or rad/s].
  double q3 = 0.0;   ///< Ankle joint channel [rad or rad/s].
};

/// Filter memory of the rate estimator.
struct RateEstimatorState {
  bool initialized = false;  ///< False until the first sample is seen.
  SensorChannels previous;   ///< Positions of the previous sample.
  SensorChannels rate;       ///< Filtered rates, v_k above [m/s, rad/s].
};

/// Pole a = exp(−2π f_c T) of the discretized low-pass filter.
double lowPassPole(double cutoff_frequency, double sample_period);

/// Feeds one sample into the estimator. The first sample only stores the
/// positions and sets every rate to zero (the robot starts at rest; any error
/// in that assumption decays like a^k). Inputs are assumed finite and
/// sample_period > 0; the controller checks both before calling.
void updateRates(const SensorReading& reading, double sample_period,
                 double cutoff_frequency, RateEstimatorState& state);

}  // namespace hoptune::controller
