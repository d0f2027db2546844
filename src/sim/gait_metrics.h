#pragma once
/// @file
/// Gait metrics of one run, computed from its hops: what the section-5
/// reproduction reports and what the optimizer scores.
///
/// Definitions (all over the hops of the run, a hop being touchdown to the
/// next touchdown):
/// - the steady window is the last `window` hops;
/// - mean speed, period, stance time, apex height, pitch range over it;
/// - speed error: |mean speed − desired speed|;
/// - supply energy per hop: hydraulic energy ∫ P_s Q_s dt drawn by both
///   actuators over a hop, mean over the window;
/// - cost of transport: supply energy over the window / (m g · distance
///   travelled over the window); infinite if the robot did not travel;
/// - steady: the window's speeds, periods and apex heights each vary by
///   less than their tolerances (max − min);
/// - hops to converge: the first hop k after which every hop's speed is
///   within `speed_tolerance` of the desired speed; −1 if never.

#include <limits>
#include <string>

#include "sim/simulation.h"

namespace hoptune::sim {

struct MetricOptions {
  double desired_speed = 0.0;  ///< [m/s]
  int window = 6;              ///< Hops in the steady window.
  double speed_tolerance = 0.1;    ///< For convergence [m/s].
  double steady_speed_spread = 0.1;   ///< [m/s]
  double steady_period_spread = 0.05;  ///< [s]
  double steady_apex_spread = 0.02;   ///< [m]
};

struct GaitMetrics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  int hops = 0;
  bool fell = false;
  std::string end_reason;
  std::string fall_detail;
  double duration = 0;         ///< Simulated [s].
  double mean_speed = kNaN;    ///< [m/s]
  double speed_error = kNaN;   ///< [m/s]
  double mean_period = kNaN;   ///< [s]
  double mean_stance_time = kNaN;  ///< [s]
  double mean_apex_height = kNaN;  ///< [m]
  double pitch_min = kNaN, pitch_max = kNaN;  ///< Over the window [rad].
  double supply_energy_per_hop = kNaN;  ///< [J]
  double cost_of_transport = kNaN;      ///< [-]
  bool steady = false;
  int hops_to_converge = -1;
};

GaitMetrics computeGaitMetrics(const RunSummary& run, double total_mass, double gravity,
                               const MetricOptions& options);

}  // namespace hoptune::sim
