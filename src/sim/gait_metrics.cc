#include "sim/gait_metrics.h"

#include <algorithm>
#include <cmath>

namespace hoptune::sim {

GaitMetrics computeGaitMetrics(const RunSummary& run, double total_mass, double gravity,
                               const MetricOptions& o) {
  GaitMetrics m;
  m.hops = static_cast<int>(run.hops.size());
  m.fell = run.fell();
  m.end_reason = toString(run.end);
  m.fall_detail = run.detail;
  m.duration = run.duration_simulated;

  for (int k = 0; k < m.hops; ++k) {
    bool all_within = true;
    for (int j = k; j < m.hops; ++j)
      all_within = all_within &&
                   std::abs(run.hops[j].forward_speed - o.desired_speed) <= o.speed_tolerance;
    if (all_within) {
      m.hops_to_converge = k;
      break;
    }
  }

  const int n = std::min(o.window, m.hops);
  if (n == 0) return m;
  const int first = m.hops - n;
  double speed = 0, period = 0, stance = 0, apex = 0, energy = 0, distance = 0;
  double s_lo = INFINITY, s_hi = -INFINITY, p_lo = INFINITY, p_hi = -INFINITY;
  double a_lo = INFINITY, a_hi = -INFINITY;
  m.pitch_min = INFINITY;
  m.pitch_max = -INFINITY;
  for (int k = first; k < m.hops; ++k) {
    const HopRecord& h = run.hops[k];
    speed += h.forward_speed;
    period += h.period();
    stance += h.stance_time();
    apex += h.apex_height;
    energy += h.supply_energy;
    distance += h.forward_speed * h.period();
    s_lo = std::min(s_lo, h.forward_speed);
    s_hi = std::max(s_hi, h.forward_speed);
    p_lo = std::min(p_lo, h.period());
    p_hi = std::max(p_hi, h.period());
    a_lo = std::min(a_lo, h.apex_height);
    a_hi = std::max(a_hi, h.apex_height);
    m.pitch_min = std::min(m.pitch_min, h.pitch_min);
    m.pitch_max = std::max(m.pitch_max, h.pitch_max);
  }
  m.mean_speed = speed / n;
  m.speed_error = std::abs(m.mean_speed - o.desired_speed);
  m.mean_period = period / n;
  m.mean_stance_time = stance / n;
  m.mean_apex_height = apex / n;
  m.supply_energy_per_hop = energy / n;
  const double work_scale = total_mass * gravity * std::abs(distance);
  m.cost_of_transport = work_scale > 0 ? energy / work_scale : INFINITY;
  m.steady = n == o.window && !m.fell && s_hi - s_lo < o.steady_speed_spread &&
             p_hi - p_lo < o.steady_period_spread && a_hi - a_lo < o.steady_apex_spread;
  return m;
}

}  // namespace hoptune::sim
