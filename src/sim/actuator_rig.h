#pragma once
/// @file
/// One hydraulic servo-actuator on a test bench (paper section 3.3, Fig. 14):
/// the piston drives a load mass on a horizontal slider, optionally against a
/// spring, or is blocked. The valve current comes from an open-loop schedule
/// or from a sampled piston-position servo, i = K (x_ref − x), which is the
/// driving test of Fig. 14 when x_ref is a sine.

#include <string>
#include <vector>

#include "sim/hydraulic_actuator.h"
#include "sim/input_schedule.h"
#include "sim/model_params.h"

namespace hoptune::sim {

struct RigOptions {
  double load_mass = 5.0;        ///< Moving load besides the piston [kg], our choice.
  double load_stiffness = 0.0;   ///< Spring from the load to ground [N/m].
  double load_force = 0.0;       ///< Constant force resisting extension [N].
  bool blocked = false;          ///< Piston held at its start position.
  double x0 = 0.0;               ///< Start position; ≤ 0 means mid-stroke [m].
  double duration = 1.0;         ///< [s]
  double sample_period = 0.0005;  ///< Current sample period, ZOH [s].
  double output_interval = 0.0005;  ///< [s]
  double accuracy = 1e-5;
  // Position servo (used when servo_gain > 0): x_ref = x0 + A sin(2π f t).
  double servo_gain = 0.0;       ///< K [A/m].
  double ref_amplitude = 0.02;   ///< A [m].
  double ref_frequency = 2.0;    ///< f [Hz].
};

struct RigSample {
  double t = 0, x = 0, xdot = 0, xddot = 0, x_ref = 0, current = 0;
  ActuatorOutput out;
};

struct RigResult {
  std::vector<RigSample> samples;
  long steps = 0;
  std::string error;  ///< Empty when the run completed.
};

/// Runs the bench. `schedule` is used when options.servo_gain == 0.
RigResult runActuatorRig(const HydraulicParams& hp, const OpenLoopSchedule& schedule,
                         const RigOptions& options);

std::string rigCsv(const std::vector<RigSample>& samples);

}  // namespace hoptune::sim
