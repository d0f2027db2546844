#pragma once
/// @file
/// One run of `hoptune simulate` once its flags or scenario file are
/// resolved: the input source (the open-loop schedule, the FSM controller,
/// or a hoptune-controller over UDP), the controller memory a state file
/// restores, the run itself, its gait metrics, and the fields the run adds
/// to summary.json. The command-line program and the Python module
/// (python/) both run through here, so that the same inputs give the same
/// summary. The caller loads the model, checks a state file, adds the
/// provenance (command line, model hash, git revision) and writes the files.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "controller/fsm_params.h"
#include "sim/fsm_source.h"
#include "sim/gait_metrics.h"
#include "sim/input_schedule.h"
#include "sim/kenken_model.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "sim/speed_tracking.h"

namespace hoptune::sim {

/// What one run needs.
struct SimulateSpec {
  std::string model_file;  ///< The model file as given (the caller records it).
  std::string title;       ///< Plot title; the FSM and UDP sources replace it.
  std::string input_kind;  ///< The open-loop input's kind ("zero", "step", "csv", ...).
  std::string scenario;    ///< The scenario file as given, or empty.
  bool plot = false;       ///< A scenario asks for its plots.
  std::vector<double> snapshots;  ///< Times of a stick-figure strip [s].
  RunOptions options;
  OpenLoopSchedule schedule;  ///< The input when `controller` is "open".
  /// "open" (the schedule), "fsm" (fsm_params) or "udp://HOST:PORT" (a
  /// running hoptune-controller, hardware in the loop).
  std::string controller = "open";
  controller::FsmParams fsm_params;  ///< For "fsm", validated by the caller.
  std::string params_file;           ///< Labels fsm_params in the summary.
  SensorNoise noise;                 ///< Encoder model of the FSM.
  double controller_timeout = 0;     ///< Longest wait for a udp:// reply [s].
  std::string sensor_log;            ///< Non-empty: write every sample there.
  /// For "fsm": a gait library scheduled over a speed profile, which then
  /// replaces fsm_params (validated by the caller: validateGaitLibrary).
  std::optional<controller::GaitSchedule> gait_schedule;
  std::string library_dir;  ///< Labels the schedule's library in the summary.
};

/// The spec of a scenario file `file` (as given; `resolve` maps the paths
/// inside it, its CSV schedule and state file, to where they are).
SimulateSpec simulateSpecFromScenario(
    const Scenario& scenario, const std::string& file,
    const std::function<std::string(const std::string&)>& resolve);

struct SimulateOutcome {
  RunResult result;
  GaitMetrics metrics;
  std::string title;  ///< The run's title (with the FSM's desired speed).
  std::optional<double> desired_speed;  ///< The FSM's ẋ_d, when it ran.
  /// What summary.json holds beyond summaryJson(): title, input, scenario,
  /// params_file, desired_speed, controller, controller_state and metrics.
  nlohmann::json extra;
  /// Notes for the user (a state file's controller memory left unused).
  std::vector<std::string> notes;
  /// With a schedule: every set it used, and how the run followed the profile.
  std::vector<ScheduleSwitch> switches;
  std::optional<SpeedTracking> tracking;
};

/// Runs `spec` on `model` (built from `model_params`). A state file's
/// controller memory (sim/controller_state_json.h) is restored into the FSM.
/// Throws what the sources and the sensor log writer throw; what happens in
/// the run itself is in the result's summary (simulation.h).
SimulateOutcome runSimulateSpec(KenkenModel& model, const ModelParams& model_params,
                                const SimulateSpec& spec);

}  // namespace hoptune::sim
