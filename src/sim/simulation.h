#pragma once
/// @file
/// One simulation run of Kenken: build the model, set the initial state,
/// integrate with the model's scheme (simulation.integrator: the project's
/// sample-to-sample Runge–Kutta, or Simbody's Runge–Kutta–Merson as the
/// reference) while the sampled controller runs every control period,
/// record, and stop
/// cleanly on a fall, a non-finite state, or an integrator failure. Nothing
/// that happens inside a run escapes as an exception: the reason is in the
/// summary.

#include <functional>
#include <string>
#include <vector>

#include "sim/disturbance.h"
#include "sim/hop_detector.h"
#include "sim/kenken_model.h"

namespace hoptune::sim {

struct RunOptions {
  double duration = 5.0;       ///< Simulated time [s].
  InitialCondition initial;
  bool record = true;          ///< Keep the time series (hops are always kept).
  bool stop_on_fall = true;
  /// Also stop, as a fall, as soon as the source reports the controller's
  /// FALLEN phase (the safe state), instead of integrating the collapse
  /// until the plant's own fall test fires. An optimizer sets this so that
  /// a candidate that has clearly fallen costs no more time.
  bool stop_on_controller_fall = false;
  /// Stop at the n-th flight apex (0: run for `duration`), counting apexes
  /// from `apex_after` seconds after the start. A run stopped there ends
  /// with EndReason::kSection.
  int stop_at_apex = 0;
  double apex_after = 0.02;
  /// Take a controller sample at the start time. A run restarted from a
  /// Poincaré section point between two samples sets this false, so that
  /// samples stay on the 0.5 ms grid of absolute time.
  bool sample_at_start = true;
  /// With sample_at_start false: when the last sample before the start was
  /// taken (so that a start exactly on the grid is not sampled twice) [s].
  double last_sample_time = -1e300;
  double accuracy = 0.0;       ///< Overrides simulation.accuracy when > 0.
  /// Pushes and ground steps of this run (sim/disturbance.h), in the order
  /// the summary records them. The ground steps hold from the start.
  std::vector<Disturbance> disturbances;
  /// Called about every 0.1 s of simulated time with the current time.
  std::function<void(double)> progress;
};

/// How a run ended.
enum class EndReason {
  kCompleted,
  kSection,  ///< Reached the requested apex.
  kFell,
  kNonFinite,
  kIntegratorFailure,
  kControllerError
};
const char* toString(EndReason r);

struct RunSummary {
  double duration_requested = 0;
  double duration_simulated = 0;
  EndReason end = EndReason::kCompleted;
  std::string detail;          ///< Why it ended, in words.
  /// Anything but a normal end (full duration, or the requested section).
  bool fell() const { return end != EndReason::kCompleted && end != EndReason::kSection; }
  std::vector<double> apex_times;  ///< Localized flight apexes [s].
  long steps = 0;              ///< Integrator steps taken.
  long step_attempts = 0;
  long realizations = 0;       ///< Dynamics evaluations (realizations).
  std::string scheme;          ///< The integration scheme that ran ("sampled", "rkm").
  double wall_time = 0;        ///< [s]
  double realtime_factor = 0;  ///< Simulated / wall time.
  std::vector<HopRecord> hops;
  /// What became of each of RunOptions::disturbances, in their order.
  std::vector<AppliedDisturbance> disturbances;
};

struct RunResult {
  RunSummary summary;
  std::vector<Sample> samples;
  SimTK::State final_state;  ///< Where the run ended (the apex, for kSection).
};

/// Runs `model` from `options.initial` with `source` sampled every control
/// period. `source` may be null (valves stay closed).
RunResult runSimulation(KenkenModel& model, InputSource* source, const RunOptions& options);

/// Same, from a state the caller prepared (e.g. a Poincaré section point).
RunResult runSimulationFrom(KenkenModel& model, InputSource* source, SimTK::State state,
                            const RunOptions& options);

}  // namespace hoptune::sim
