#pragma once
/// @file
/// Closed-loop runs of the FSM controller at a list of desired speeds with
/// one parameter set, as in the paper's section 5 ("only the desired forward
/// speed ẋ_d is varied"), and the table that reports them.

#include <string>
#include <vector>

#include "controller/fsm_params.h"
#include "sim/gait_metrics.h"
#include "sim/model_params.h"
#include "sim/simulation.h"

namespace hoptune::sim {

struct SpeedRun {
  double desired_speed = 0;
  GaitMetrics metrics;
  RunResult result;  ///< Samples only if recording was asked for.
};

/// One closed-loop run from `initial` at desired speed `speed`. Never throws
/// for a failed run; the failure is in the metrics.
SpeedRun runAtSpeed(const ModelParams& model, controller::FsmParams params, double speed,
                    double duration, const InitialCondition& initial, bool record);

/// Markdown table: desired speed, outcome, hops, mean speed, speed error,
/// hops to converge, period, stance time, apex, pitch range, CoT.
std::string speedTable(const std::vector<SpeedRun>& runs);

}  // namespace hoptune::sim
