#pragma once
/// @file
/// One simulation run of Kenken: build the model, set the initial state,
/// integrate with the error-controlled Runge–Kutta–Merson integrator while
/// the sampled controller runs every control period, record, and stop
/// cleanly on a fall, a non-finite state, or an integrator failure. Nothing
/// that happens inside a run escapes as an exception: the reason is in the
/// summary.

#include <functional>
#include <string>
#include <vector>

#include "sim/hop_detector.h"
#include "sim/kenken_model.h"

namespace hoptune::sim {

struct RunOptions {
  double duration = 5.0;       ///< Simulated time [s].
  InitialCondition initial;
  bool record = true;          ///< Keep the time series (hops are always kept).
  bool stop_on_fall = true;
  double accuracy = 0.0;       ///< Overrides simulation.accuracy when > 0.
  /// Called about every 0.1 s of simulated time with the current time.
  std::function<void(double)> progress;
};

/// How a run ended.
enum class EndReason { kCompleted, kFell, kNonFinite, kIntegratorFailure, kControllerError };
const char* toString(EndReason r);

struct RunSummary {
  double duration_requested = 0;
  double duration_simulated = 0;
  EndReason end = EndReason::kCompleted;
  std::string detail;          ///< Why it ended, in words.
  bool fell() const { return end != EndReason::kCompleted; }
  long steps = 0;              ///< Integrator steps taken.
  long step_attempts = 0;
  long realizations = 0;       ///< Dynamics evaluations (realizations).
  double wall_time = 0;        ///< [s]
  double realtime_factor = 0;  ///< Simulated / wall time.
  std::vector<HopRecord> hops;
};

struct RunResult {
  RunSummary summary;
  std::vector<Sample> samples;
};

/// Runs `model` from `options.initial` with `source` sampled every control
/// period. `source` may be null (valves stay closed).
RunResult runSimulation(KenkenModel& model, InputSource* source, const RunOptions& options);

/// Same, from a state the caller prepared (e.g. a Poincaré section point).
RunResult runSimulationFrom(KenkenModel& model, InputSource* source, SimTK::State state,
                            const RunOptions& options);

}  // namespace hoptune::sim
