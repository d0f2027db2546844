#include "sim/simulate_run.h"

#include <cmath>
#include <memory>

#include "robot/udp_link.h"
#include "sim/controller_state_json.h"
#include "sim/recording_source.h"
#include "sim/run_output.h"
#include "sim/udp_source.h"

namespace hoptune::sim {

SimulateSpec simulateSpecFromScenario(
    const Scenario& sc, const std::string& file,
    const std::function<std::string(const std::string&)>& resolve) {
  SimulateSpec s;
  s.model_file = sc.model;
  s.title = sc.title.empty() ? file : sc.title;
  s.input_kind = sc.input_kind;
  s.scenario = file;
  s.plot = true;
  s.snapshots = sc.snapshots;
  s.schedule = sc.csv.empty() ? OpenLoopSchedule(sc.hip, sc.knee)
                              : OpenLoopSchedule::fromCsv(resolve(sc.csv));
  s.options = sc.run;
  if (s.options.initial.kind == InitialCondition::Kind::kFile)
    s.options.initial.state_file = resolve(s.options.initial.state_file);
  return s;
}

namespace {

/// Title and summary fields of a scheduled run; its metrics are against the
/// profile's last speed.
void describeSchedule(const SimulateSpec& spec, SimulateOutcome& out) {
  const controller::GaitSchedule& g = *spec.gait_schedule;
  out.title = "FSM gait library " + spec.library_dir + ", speed profile " +
              controller::toString(g.profile) + " (" + controller::toString(g.profile.shape) +
              ", " + controller::toString(g.blend) + ")";
  out.desired_speed = g.profile.points.back().speed;
  out.extra["library"] = spec.library_dir;
  out.extra["speed_profile"] = controller::toString(g.profile);
  out.extra["profile_shape"] = controller::toString(g.profile.shape);
  out.extra["blend"] = controller::toString(g.blend);
  out.extra["desired_speed"] = *out.desired_speed;
}

void addTracking(const controller::GaitSchedule& g, const FsmSource& fsm, SimulateOutcome& out) {
  out.switches = fsm.switches();
  out.tracking = trackSpeed(out.result.summary, g.profile, out.switches);
  const SpeedTracking& t = *out.tracking;
  nlohmann::json segments = nlohmann::json::array();
  for (const SegmentTracking& s : t.segments)
    segments.push_back({{"start", s.start}, {"end", s.end}, {"speed_from", s.speed_from},
                        {"speed_to", s.speed_to}, {"hops", s.hops},
                        {"rms_error", std::isfinite(s.rms_error) ? nlohmann::json(s.rms_error) : nlohmann::json()},
                        {"mean_error", std::isfinite(s.mean_error) ? nlohmann::json(s.mean_error) : nlohmann::json()}});
  out.extra["transition"] = {{"fell", t.fell}, {"hops", t.hops.size()}, {"set_changes", t.switches},
                             {"segments", segments}, {"summary", trackingSummaryLine(t)}};
}

}  // namespace

SimulateOutcome runSimulateSpec(KenkenModel& model, const ModelParams& model_params,
                                const SimulateSpec& spec) {
  SimulateOutcome out;
  out.title = spec.title;
  std::string input_kind = spec.input_kind;
  RunOptions options = spec.options;
  nlohmann::json& extra = out.extra;
  extra = nlohmann::json::object();

  // The input source: the schedule, or a controller in its place.
  OpenLoopSchedule schedule = spec.schedule;
  InputSource* source = &schedule;
  std::unique_ptr<FsmSource> fsm;
  std::unique_ptr<UdpSource> udp;
  if (spec.controller == "fsm" && spec.gait_schedule) {
    // The first set is the profile's at the start: t = 0, or the time of a
    // state file's last controller sample.
    std::optional<ControllerSnapshot> snap;
    if (options.initial.kind == InitialCondition::Kind::kFile)
      snap = readControllerSnapshot(options.initial.state_file);
    fsm = std::make_unique<FsmSource>(*spec.gait_schedule, spec.noise,
                                      snap ? snap->last_sample_time : 0.0);
    source = fsm.get();
    input_kind = "fsm";
    describeSchedule(spec, out);
  } else if (spec.controller == "fsm") {
    fsm = std::make_unique<FsmSource>(spec.fsm_params, spec.noise);
    source = fsm.get();
    input_kind = "fsm";
    out.title = "FSM controller, xdot_d = " +
                std::to_string(spec.fsm_params.xdot_d).substr(0, 4) + " m/s";
    out.desired_speed = spec.fsm_params.xdot_d;
    extra["params_file"] = spec.params_file;
    extra["desired_speed"] = spec.fsm_params.xdot_d;
  } else if (spec.controller.rfind("udp://", 0) == 0) {
    // Hardware in the loop: a running hoptune-controller is the controller.
    udp = std::make_unique<UdpSource>(robot::parseUdpUrl(spec.controller),
                                      spec.controller_timeout);
    source = udp.get();
    input_kind = "udp";
    out.title = "FSM controller over " + spec.controller;
    extra["controller"] = spec.controller;
  }

  if (options.initial.kind == InitialCondition::Kind::kFile) {
    // A state file written by `hoptune poincare` also holds the controller's
    // memory and the time of its last sample: restore both, so the run
    // continues the stride instead of restarting the controller.
    const std::optional<ControllerSnapshot> snap =
        readControllerSnapshot(options.initial.state_file);
    if (snap && fsm) {
      fsm->mutableState() = snap->fsm;
      options.sample_at_start = false;
      options.last_sample_time = snap->last_sample_time;
      extra["controller_state"] = "restored from " + options.initial.state_file;
    } else if (snap) {
      out.notes.push_back(options.initial.state_file +
                          ": its controller memory is for the FSM controller and is not used here");
    }
  }

  std::unique_ptr<RecordingSource> recorder;
  if (!spec.sensor_log.empty()) {
    recorder = std::make_unique<RecordingSource>(*source);
    source = recorder.get();
  }
  out.result = runSimulation(model, source, options);
  if (recorder) writeSensorLog(spec.sensor_log, recorder->rows());

  extra["title"] = out.title;
  extra["input"] = input_kind;
  if (!spec.scenario.empty()) extra["scenario"] = spec.scenario;
  MetricOptions mo;
  mo.desired_speed = out.desired_speed.value_or(0.0);
  out.metrics = computeGaitMetrics(out.result.summary, model.totalMass(),
                                   model_params.simulation.gravity, mo);
  extra["metrics"] = metricsJson(out.metrics);
  if (spec.gait_schedule && fsm) addTracking(*spec.gait_schedule, *fsm, out);
  return out;
}

}  // namespace hoptune::sim
