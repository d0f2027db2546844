#include "sim/speed_sweep.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "sim/fsm_source.h"
#include "sim/kenken_model.h"
#include "common/text.h"

namespace hoptune::sim {

SpeedRun runAtSpeed(const ModelParams& model_params, controller::FsmParams params, double speed,
                    double duration, const InitialCondition& initial, bool record) {
  SpeedRun out;
  out.desired_speed = speed;
  params.xdot_d = speed;
  KenkenModel model(model_params);
  FsmSource source(params);
  RunOptions opt;
  opt.duration = duration;
  opt.initial = initial;
  opt.record = record;
  out.result = runSimulation(model, &source, opt);
  MetricOptions mo;
  mo.desired_speed = speed;
  out.metrics = computeGaitMetrics(out.result.summary, model.totalMass(),
                                   model_params.simulation.gravity, mo);
  return out;
}

std::string speedTable(const std::vector<SpeedRun>& runs) {
  std::ostringstream os;
  os << "| ẋ_d [m/s] | outcome | time [s] | hops | mean ẋ [m/s] | error [m/s] | hops to ±0.1 | "
        "period [s] | stance [s] | apex z [m] | pitch [deg] | CoT |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const GaitMetrics& m = r.metrics;
    const std::string outcome =
        m.fell ? "fell: " + m.fall_detail : (m.steady ? "steady" : "no fall, not steady");
    os << "| " << common::tableNumber(r.desired_speed, "%.2f") << " | " << outcome << " | "
       << common::tableNumber(m.duration, "%.1f") << " | " << m.hops << " | " << common::tableNumber(m.mean_speed, "%.3f") << " | "
       << common::tableNumber(m.speed_error, "%.3f") << " | "
       << (m.hops_to_converge >= 0 ? std::to_string(m.hops_to_converge) : "never") << " | "
       << common::tableNumber(m.mean_period, "%.3f") << " | " << common::tableNumber(m.mean_stance_time, "%.3f") << " | "
       << common::tableNumber(m.mean_apex_height, "%.3f") << " | "
       << common::tableNumber(m.pitch_min * 180 / M_PI, "%.1f") << " … " << common::tableNumber(m.pitch_max * 180 / M_PI, "%.1f")
       << " | " << common::tableNumber(m.cost_of_transport, "%.2f") << " |\n";
  }
  return os.str();
}

}  // namespace hoptune::sim
