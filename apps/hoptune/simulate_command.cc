// `hoptune simulate`: one run of the Kenken model.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hoptune/cli_range.h"
#include "hoptune/commands.h"
#include "controller/fsm_params.h"
#include "sim/disturbance.h"
#include "sim/fsm_source.h"
#include "sim/gait_library.h"
#include "sim/input_schedule.h"
#include "sim/kenken_model.h"
#include "sim/run_output.h"
#include "sim/scenario.h"
#include "sim/simulate_run.h"
#include "sim/simulation.h"

namespace hoptune::app {
namespace {

struct SimulateArgs {
  std::string model = kDefaultModel;
  std::string out = "out/simulate";
  bool out_given = false;  ///< --out on the command line (it then overrides a scenario's output).
  double duration = 5.0;
  std::string initial = "drop";
  double drop_height = 0.1;
  double leg_length = 0.45;
  double initial_speed = 0.0;
  std::string input = "zero";
  double i1 = 0.0, i2 = 0.0;
  double step_time = 0.0;
  double frequency = 1.0;
  std::string csv;
  double accuracy = 0.0;
  bool plot = false;
  bool animate = false;
  bool quiet = false;
  std::string scenario;
  std::vector<double> snapshots;
  std::string controller = "open";
  std::string params_file = "studies/fsm_baseline.yaml";
  double speed = std::numeric_limits<double>::quiet_NaN();
  sim::SensorNoise noise;
  double controller_timeout_ms = 100.0;
  std::string sensor_log;
  std::vector<std::string> pushes;        ///< --push specs (sim/disturbance.h).
  std::vector<std::string> ground_steps;  ///< --ground-step specs.
  std::string library;        ///< --library: a gait library's results folder.
  std::string speed_profile;  ///< --speed-profile "t:v,...".
  std::string profile_shape = "ramp";
  std::string blend = "interpolate";
};

/// The --push and --ground-step disturbances, in the order given (pushes
/// first), appended to those of a scenario file.
void addDisturbanceFlags(const SimulateArgs& a, sim::RunOptions& options) {
  for (const std::string& spec : a.pushes) {
    sim::Disturbance d;
    d.push = sim::parsePush(spec, "--push");
    options.disturbances.push_back(d);
  }
  for (const std::string& spec : a.ground_steps) {
    sim::Disturbance d;
    d.kind = sim::Disturbance::Kind::kGroundStep;
    d.ground_step = sim::parseGroundStep(spec, "--ground-step");
    options.disturbances.push_back(d);
  }
}

/// A CLI11 check that `parse` accepts a value of `flag` (its message names
/// the field, the value and the valid range; CLI11 puts the flag before it).
template <class Parse>
CLI::Validator disturbanceSpec(const std::string& flag, const char* name, Parse parse) {
  return CLI::Validator(
      [flag, parse](std::string& v) {
        try {
          parse(v, flag);
          return std::string();
        } catch (const std::exception& e) {
          const std::string m = e.what();
          const std::string own = flag + ": ";
          return m.rfind(own, 0) == 0 ? m.substr(own.size()) : m;
        }
      },
      name);
}

sim::ChannelSchedule channel(const SimulateArgs& a, double value) {
  sim::ChannelSchedule c;
  if (a.input == "zero") c.kind = sim::ChannelSchedule::Kind::kZero;
  if (a.input == "constant") c.kind = sim::ChannelSchedule::Kind::kConstant;
  if (a.input == "step") c.kind = sim::ChannelSchedule::Kind::kStep;
  if (a.input == "sine") c.kind = sim::ChannelSchedule::Kind::kSine;
  c.value = value;
  c.step_time = a.step_time;
  c.amplitude = value;
  c.frequency = a.frequency;
  return c;
}

sim::SimulateSpec fromFlags(const SimulateArgs& a) {
  sim::SimulateSpec r;
  r.model_file = a.model;
  r.title = "hoptune simulate (" + a.input + ")";
  r.input_kind = a.input;
  r.plot = a.plot;
  r.snapshots = a.snapshots;
  r.schedule = a.input == "csv" ? sim::OpenLoopSchedule::fromCsv(resolveDataPath(a.csv))
                                : sim::OpenLoopSchedule(channel(a, a.i1), channel(a, a.i2));
  sim::RunOptions& opt = r.options;
  opt.duration = a.duration;
  opt.accuracy = a.accuracy;
  if (a.initial == "drop") {
    opt.initial.kind = sim::InitialCondition::Kind::kDrop;
  } else if (a.initial == "standing") {
    opt.initial.kind = sim::InitialCondition::Kind::kStanding;
  } else {
    opt.initial.kind = sim::InitialCondition::Kind::kFile;
    opt.initial.state_file = resolveDataPath(a.initial);
  }
  opt.initial.drop_height = a.drop_height;
  opt.initial.leg_length = a.leg_length;
  opt.initial.forward_speed = a.initial_speed;
  return r;
}

/// A gait library scheduled over a speed profile: --library and
/// --speed-profile go together, select the FSM controller, and replace
/// --params and --speed; --profile-shape and --blend need them.
void resolveLibraryFlags(const CLI::App& cmd, SimulateArgs& a) {
  auto given = [&](const std::string& flag) { return cmd.count(flag) > 0; };
  auto refuse = [](const std::string& flag, const std::string& why) {
    throw CLI::ValidationError(flag, why);
  };
  const bool library = given("--library"), profile = given("--speed-profile");
  if (library && !profile) refuse("--library", "needs --speed-profile \"t0:v0,t1:v1,...\"");
  if (profile && !library) refuse("--speed-profile", "needs --library DIR (a gait library)");
  for (const char* f : {"--profile-shape", "--blend"})
    if (given(f) && !library) refuse(f, "needs --library DIR and --speed-profile");
  if (!library) return;
  for (const char* f : {"--params", "--speed"})
    if (given(f)) refuse(f, "is replaced by --library's sets and --speed-profile's speeds");
  if (given("--controller") && a.controller != "fsm")
    refuse("--library", "runs the FSM controller, not --controller " + a.controller);
  if (!given("--controller"))
    std::cerr << "simulate: --library given: running the FSM controller (--controller fsm)\n";
  a.controller = "fsm";
}

/// The gait library of --library scheduled over --speed-profile, validated;
/// warns on stderr when the library was tuned on another model.
controller::GaitSchedule loadSchedule(const SimulateArgs& a, const sim::ModelParams& params,
                                      const std::string& model_file) {
  const sim::GaitLibraryFiles lib = sim::loadGaitLibrary(a.library, "--library", resolveDataPath);
  if (const std::string w = sim::libraryModelWarning(a.library, params, model_file, resolveDataPath);
      !w.empty())
    std::cerr << "simulate: " << w << "\n";
  controller::GaitSchedule g;
  g.library = lib.library;
  g.blend = controller::gaitBlendFromString(a.blend, "--blend");
  g.profile = controller::profileForLibrary(
      g.library, a.speed_profile, "--speed-profile",
      controller::profileShapeFromString(a.profile_shape, "--profile-shape"));
  return g;
}

/// No flag is silently ignored (issue 21): a flag this run would not use is
/// refused, naming what it needs. --params, --speed or a sensor-noise flag
/// without --controller selects the FSM controller (said on stderr), since
/// the default open-loop run would otherwise fall with zero currents.
void resolveFlags(const CLI::App& cmd, SimulateArgs& a) {
  auto given = [&](const std::string& flag) { return cmd.count(flag) > 0; };
  auto refuse = [](const std::string& flag, const std::string& why) {
    throw CLI::ValidationError(flag, why);
  };
  const std::vector<std::string> fsm_only = {
      "--params",      "--speed",           "--joint-resolution", "--boom-resolution",
      "--pitch-resolution", "--joint-noise", "--boom-noise",        "--noise-seed"};
  const std::vector<std::string> open_loop_only = {"--input", "--i1",        "--i2",
                                                   "--step-time", "--frequency", "--csv"};
  const std::vector<std::string> set_by_scenario = {
      "--model",       "--duration", "--initial",  "--drop-height", "--leg-length",
      "--initial-speed", "--accuracy", "--plot",     "--snapshots"};
  if (given("--scenario")) {
    for (const std::string& f : set_by_scenario)
      if (given(f)) refuse(f, "is set by the --scenario file; edit the file instead");
    for (const std::string& f : open_loop_only)
      if (given(f)) refuse(f, "is set by the --scenario file (its input section)");
  }
  resolveLibraryFlags(cmd, a);
  if (!given("--controller")) {
    for (const std::string& f : fsm_only)
      if (given(f)) {
        a.controller = "fsm";
        std::cerr << "simulate: " << f << " given: running the FSM controller (--controller fsm)\n";
        break;
      }
  }
  const std::string controller = "--controller " + a.controller;
  if (a.controller != "fsm")
    for (const std::string& f : fsm_only)
      if (given(f)) refuse(f, "applies to --controller fsm only, not to " + controller);
  if (a.controller != "open")
    for (const std::string& f : open_loop_only)
      if (given(f)) refuse(f, "sets open-loop currents, which " + controller + " replaces");
  if (a.controller.rfind("udp://", 0) != 0 && given("--controller-timeout-ms"))
    refuse("--controller-timeout-ms", "applies to --controller udp://HOST:PORT only");
  if (given("--step-time") && a.input != "step") refuse("--step-time", "needs --input step");
  if (given("--frequency") && a.input != "sine") refuse("--frequency", "needs --input sine");
  for (const char* f : {"--i1", "--i2"})
    if (given(f) && (a.input == "zero" || a.input == "csv"))
      refuse(f, "needs --input constant, step or sine, not " + a.input);
  if (given("--csv") && a.input != "csv") refuse("--csv", "needs --input csv");
  if (a.input == "csv" && a.csv.empty()) refuse("--csv", "--input csv needs --csv FILE");
  if (given("--drop-height") && a.initial != "drop") refuse("--drop-height", "needs --initial drop");
  for (const char* f : {"--leg-length", "--initial-speed"})
    if (given(f) && a.initial != "drop" && a.initial != "standing")
      refuse(f, "needs --initial drop or standing; a state file sets the whole state");
}

/// The per-hop table, segment errors and figure of a scheduled run, and its
/// summary line on stdout.
void writeTransition(const std::string& out_dir, const sim::SimulateSpec& run,
                     const sim::SimulateOutcome& outcome) {
  std::string command;
  for (const std::string& arg : commandLine()) command += (command.empty() ? "" : " ") + arg;
  const std::string heading = "# Speed transition: " + run.library_dir + "\n\nMade by `" +
                              command + "`; profile " +
                              controller::toString(run.gait_schedule->profile) + " (" +
                              controller::toString(run.gait_schedule->profile.shape) + "), sets " +
                              controller::toString(run.gait_schedule->blend) + ".";
  const std::string err =
      sim::writeTrackingOutputs(out_dir, *outcome.tracking, run.gait_schedule->profile, outcome.title, heading);
  if (!err.empty()) std::cerr << "simulate: transition figure skipped: " << err << "\n";
  std::printf("simulate: transition: %s\n", sim::trackingSummaryLine(*outcome.tracking).c_str());
  std::printf("simulate: wrote %s/transition.csv, transition.md%s\n", out_dir.c_str(),
              err.empty() ? " and transition.png/.svg" : "");
}

int runSimulate(const SimulateArgs& a) {
  sim::SimulateSpec run;
  std::string out_dir = a.out;
  if (a.scenario.empty()) {
    run = fromFlags(a);
  } else {
    const sim::Scenario sc = sim::loadScenario(resolveDataPath(a.scenario));
    run = sim::simulateSpecFromScenario(sc, a.scenario, resolveDataPath);
    // --out, when given, redirects the scenario's output folder (`hoptune
    // check` re-runs a recorded scenario into a scratch folder this way).
    if (!a.out_given) out_dir = sc.output;
  }
  const sim::ModelParams params = sim::loadModelParams(resolveDataPath(run.model_file));
  sim::KenkenModel model(params);
  // A bad state file is refused here, exit 2, before any output is written.
  if (run.options.initial.kind == sim::InitialCondition::Kind::kFile)
    sim::checkStateFile(model, run.options.initial.state_file);
  // On a terminal one line rewrites itself; in a log, a line per tenth of
  // the run (at least 1 s of simulated time apart).
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  double next_line = 0.0;
  if (!a.quiet)
    run.options.progress = [&](double t) {
      if (tty) {
        std::fprintf(stderr, "\rsimulate: t = %6.2f / %.2f s", t, run.options.duration);
      } else if (t >= next_line) {
        std::fprintf(stderr, "simulate: t = %6.2f / %.2f s\n", t, run.options.duration);
        next_line = t + std::max(1.0, run.options.duration / 10.0);
      }
    };
  run.controller = a.controller;
  if (!a.library.empty()) {
    run.gait_schedule = loadSchedule(a, params, run.model_file);
    run.library_dir = a.library;
    run.noise = a.noise;
  } else if (a.controller == "fsm") {
    controller::FsmParams p = controller::readFsmParams(resolveDataPath(a.params_file));
    if (!std::isnan(a.speed)) p.xdot_d = a.speed;
    controller::validate(p, a.params_file);
    run.fsm_params = p;
    run.params_file = a.params_file;
    run.noise = a.noise;
  }
  addDisturbanceFlags(a, run.options);
  run.controller_timeout = a.controller_timeout_ms / 1000.0;
  run.sensor_log = a.sensor_log;
  const sim::SimulateOutcome outcome = sim::runSimulateSpec(model, params, run);
  for (const std::string& note : outcome.notes) std::cerr << "simulate: " << note << "\n";
  const sim::RunResult& result = outcome.result;
  const sim::GaitMetrics& metrics = outcome.metrics;
  if (!a.quiet && tty) std::fprintf(stderr, "\n");
  nlohmann::json extra = outcome.extra;
  extra.update(provenanceJson(run.model_file, params));  // command, model_file, model_hash, git_revision
  sim::writeRunOutputs(out_dir, result, extra);
  sim::removeRunPlots(out_dir);  // the plots below are of this run, or there are none
  sim::removeRunAnimation(out_dir);
  sim::removeTrackingOutputs(out_dir);  // a scheduled run writes them again below
  if (a.animate) {
    sim::AnimationInfo info;
    info.title = outcome.title;
    if (outcome.desired_speed) info.desired_speed = *outcome.desired_speed;
    std::string err;
    if (!sim::writeRunAnimation(out_dir, model, result.samples, info, &err))
      std::cerr << "simulate: animation.gif skipped: " << err << "\n";
  }
  if (run.plot) {
    std::string err;
    sim::RunPlotInfo plot_info;
    plot_info.title = outcome.title;
    if (outcome.desired_speed) plot_info.desired_speed = *outcome.desired_speed;
    if (!sim::writeRunPlots(out_dir, result, plot_info, &err))
      std::cerr << "simulate: plots skipped: " << err << "\n";
  }
  if (!run.snapshots.empty()) {
    std::string err;
    if (!sim::writeStickFigures(out_dir, model, result.samples, run.snapshots, outcome.title, &err))
      std::cerr << "simulate: stick figures skipped: " << err << "\n";
  }
  if (outcome.tracking) writeTransition(out_dir, run, outcome);
  const auto& s = result.summary;
  std::printf("simulate: %s after %.3f s (%s); %ld steps, %zu hops, realtime factor %.2f\n",
              sim::toString(s.end), s.duration_simulated, s.detail.empty() ? "-" : s.detail.c_str(),
              s.steps, s.hops.size(), s.realtime_factor);
  if (metrics.hops > 0)
    std::printf("simulate: last %d hops: speed %.3f m/s, period %.3f s, apex %.3f m, pitch "
                "[%.1f, %.1f] deg, %s, CoT %.2f\n",
                std::min(sim::MetricOptions().window, metrics.hops), metrics.mean_speed, metrics.mean_period,
                metrics.mean_apex_height, metrics.pitch_min * 180 / M_PI,
                metrics.pitch_max * 180 / M_PI, metrics.steady ? "steady" : "not steady",
                metrics.cost_of_transport);
  std::printf("simulate: wrote %s/timeseries.csv and %s/summary.json\n", out_dir.c_str(),
              out_dir.c_str());
  return 0;
}

}  // namespace

void addSimulateCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate Kenken and write CSV, summary, plots");
  cmd->add_option("--model", args->model, "Model YAML file")->capture_default_str();
  CLI::Option* out = cmd->add_option(
      "--out", args->out, "Output directory (given with --scenario: instead of its output)");
  out->capture_default_str();
  cmd->add_option("--duration", args->duration, "Simulated time [s]")
      ->check(realIn(0.0, 3600.0, "s"))->capture_default_str();
  cmd->add_option("--initial", args->initial,
                  "Initial condition: drop, standing, or a state JSON file")
      ->capture_default_str();
  cmd->add_option("--drop-height", args->drop_height, "Toe height for a drop [m]")
      ->check(realIn(0.0, 2.0, "m"))->capture_default_str();
  cmd->add_option("--leg-length", args->leg_length, "Virtual leg length of the nominal pose [m]")
      ->check(realIn(0.31, 0.52, "m"))->capture_default_str();
  cmd->add_option("--initial-speed", args->initial_speed, "Initial forward speed [m/s]")
      ->check(realIn(-5.0, 5.0, "m/s"))->capture_default_str();
  cmd->add_option("--input", args->input, "Open-loop currents: zero, constant, step, sine, csv")
      ->check(CLI::IsMember({"zero", "constant", "step", "sine", "csv"}))->capture_default_str();
  cmd->add_option("--i1", args->i1, "Hip current: constant/step value or sine amplitude [A]")
      ->check(realIn(-0.1, 0.1, "A"));
  cmd->add_option("--i2", args->i2, "Knee current: constant/step value or sine amplitude [A]")
      ->check(realIn(-0.1, 0.1, "A"));
  cmd->add_option("--step-time", args->step_time, "Step time [s]")
      ->check(realIn(0.0, 3600.0, "s"));
  cmd->add_option("--frequency", args->frequency, "Sine frequency [Hz]")
      ->check(realIn(0.0, 1000.0, "Hz"));
  cmd->add_option("--csv", args->csv, "Schedule CSV with header t,i1,i2 (for --input csv)");
  cmd->add_option("--accuracy", args->accuracy, "Integrator accuracy (default: model file)")
      ->check(realIn(1e-12, 0.1, ""));
  cmd->add_flag("--plot", args->plot, "Write the run's figures, PNG and SVG (needs gnuplot)");
  cmd->add_flag("--animate", args->animate,
                "Write the gait viewer animation.html (self-contained) and animation.gif "
                "(needs gnuplot)");
  cmd->add_flag("--quiet", args->quiet, "No progress line");
  cmd->add_option("--scenario", args->scenario,
                  "Scenario YAML (studies/...); replaces the run flags above");
  cmd->add_option("--controller", args->controller,
                  "Input source: open (the --input schedule), fsm (src/controller), or "
                  "udp://HOST:PORT (a running hoptune-controller, hardware in the loop)")
      ->check(CLI::Validator(
          [](std::string& v) {
            return v == "open" || v == "fsm" || v.rfind("udp://", 0) == 0
                       ? std::string()
                       : "expected open, fsm or udp://HOST:PORT, got '" + v + "'";
          },
          "open|fsm|udp://HOST:PORT"))
      ->capture_default_str();
  cmd->add_option("--controller-timeout-ms", args->controller_timeout_ms,
                  "Longest wait for each reply of a udp:// controller [ms]")
      ->check(realIn(1.0, 60000.0, "ms"))->capture_default_str();
  cmd->add_option("--sensor-log", args->sensor_log,
                  "Write every controller sample (sensor frame and applied currents) as a sensor "
                  "log for hoptune-controller --replay");
  cmd->add_option("--params", args->params_file, "FSM parameter YAML; without --controller it selects the FSM controller")
      ->capture_default_str();
  cmd->add_option("--speed", args->speed,
                  "Desired forward speed, overrides xdot_d [m/s]; without --controller it "
                  "selects the FSM controller")
      ->check(desiredSpeed());
  cmd->add_option("--library", args->library,
                  "A gait library's results folder (DIR/v_<speed>/best_params.yaml): the FSM "
                  "switches to its set for --speed-profile's speed at every flight apex");
  cmd->add_option("--speed-profile", args->speed_profile,
                  "Desired speed over time for --library: \"t0:v0,t1:v1,...\" [s:m/s], t0 = 0, "
                  "times increasing, speeds within the library's");
  cmd->add_option("--profile-shape", args->profile_shape,
                  "Between breakpoints: ramp (linear) or step")
      ->check(CLI::IsMember({"ramp", "step"}))->capture_default_str();
  cmd->add_option("--blend", args->blend,
                  "Set between two tuned speeds: interpolate (linear in every gain) or nearest")
      ->check(CLI::IsMember({"interpolate", "nearest"}))->capture_default_str();
  cmd->add_option("--joint-resolution", args->noise.joint_resolution,
                  "Joint encoder quantum for the FSM [rad] (0 = ideal)")->check(realIn(0.0, 0.1, "rad"));
  cmd->add_option("--boom-resolution", args->noise.boom_resolution,
                  "Boom x/z encoder quantum [m] (0 = ideal)")->check(realIn(0.0, 0.01, "m"));
  cmd->add_option("--pitch-resolution", args->noise.pitch_resolution,
                  "Boom pitch encoder quantum [rad] (0 = ideal)")->check(realIn(0.0, 0.1, "rad"));
  cmd->add_option("--joint-noise", args->noise.joint_noise, "Joint encoder noise std [rad]")
      ->check(realIn(0.0, 0.1, "rad"));
  cmd->add_option("--boom-noise", args->noise.boom_noise, "Boom encoder noise std [m]")
      ->check(realIn(0.0, 0.01, "m"));
  cmd->add_option("--noise-seed", args->noise.seed, "Seed of the encoder noise");
  cmd->add_option("--snapshots", args->snapshots, "Times [s] of a stick-figure strip")
      ->check(realIn(0.0, 3600.0, "s"));
  cmd->add_option("--push", args->pushes,
                  "An impulse on the body, repeatable: \"t=3.0,jx=2.5\" (time [s], impulse "
                  "[N s]), \"phase=mid_flight,after=4,n=1,jx=-2.5,jz=0,duration=0.01\" (phases: "
                  "apex, mid_flight, touchdown, mid_stance, lift_off), or \"standard\" "
                  "(docs/studies.md) with fields to change; added to a scenario's")
      ->check(disturbanceSpec("--push", "PUSH", sim::parsePush))
      ->expected(1)
      ->take_all();
  cmd->add_option("--ground-step", args->ground_steps,
                  "A step of the ground height, repeatable: \"x=2.0,dz=0.02\" (the floor is dz "
                  "[m] higher for x >= x [m]); added to a scenario's")
      ->check(disturbanceSpec("--ground-step", "STEP", sim::parseGroundStep))
      ->expected(1)
      ->take_all();
  cmd->callback([cmd, args, out, &exit_code] {
    args->out_given = out->count() > 0;
    resolveFlags(*cmd, *args);
    exit_code = runSimulate(*args);
  });
}

}  // namespace hoptune::app
