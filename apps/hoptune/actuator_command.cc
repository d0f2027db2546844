// `hoptune actuator`: one servo-actuator on a test bench (paper Fig. 14).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "common/gnuplot.h"
#include "common/text.h"
#include "hoptune/cli_range.h"
#include "hoptune/commands.h"
#include "sim/actuator_rig.h"
#include "common/atomic_file.h"
#include "sim/run_output.h"

namespace hoptune::app {
namespace {

struct ActuatorArgs {
  std::string model = kDefaultModel;
  std::string out = "out/actuator";
  std::string mode = "servo";
  double current = 0.005;
  double frequency = 2.0;
  double amplitude = 0.02;
  double gain = 0.5;
  double step_time = 0.05;
  bool plot = false;
  sim::RigOptions rig;
};

int runActuator(ActuatorArgs a) {
  const sim::ModelParams params = sim::loadModelParams(resolveDataPath(a.model));
  sim::ChannelSchedule ch;
  if (a.mode == "servo") {
    a.rig.servo_gain = a.gain;
    a.rig.ref_amplitude = a.amplitude;
    a.rig.ref_frequency = a.frequency;
  } else if (a.mode == "step") {
    ch.kind = sim::ChannelSchedule::Kind::kStep;
    ch.value = a.current;
    ch.step_time = a.step_time;
  } else {  // sine
    ch.kind = sim::ChannelSchedule::Kind::kSine;
    ch.amplitude = a.current;
    ch.frequency = a.frequency;
  }
  const sim::OpenLoopSchedule schedule(ch, ch);
  const sim::RigResult r = sim::runActuatorRig(params.hydraulics, schedule, a.rig);
  common::makeDirectories(a.out);
  common::writeFileAtomic(a.out + "/actuator.csv", sim::rigCsv(r.samples));

  double max_speed = 0, max_force = 0, rms_error = 0;
  int n = 0;
  for (const auto& s : r.samples) {
    max_speed = std::max(max_speed, std::abs(s.xdot));
    max_force = std::max(max_force, std::abs(s.out.force));
    if (std::isfinite(s.x_ref)) {
      rms_error += (s.x - s.x_ref) * (s.x - s.x_ref);
      ++n;
    }
  }
  nlohmann::json j;
  j["mode"] = a.mode;
  j.update(provenanceJson(a.model, params));  // command, model_file, model_hash, git_revision
  j["error"] = r.error;
  j["integrator_steps"] = r.steps;
  j["max_speed"] = max_speed;
  j["max_force"] = max_force;
  j["rated_force"] = params.hydraulics.supply_pressure * params.hydraulics.capArea();
  j["rated_no_load_speed"] = sim::noLoadSpeed(params.hydraulics, 1.0);
  if (n > 0) j["tracking_rms_error"] = std::sqrt(rms_error / n);
  common::writeFileAtomic(a.out + "/summary.json", j.dump(2) + "\n");

  if (a.plot) {
    // Fig. 14's layout; the figure reads actuator.csv beside it.
    common::Figure fig;
    fig.stem = "actuator";
    fig.body =
        "set datafile separator ','\nset encoding utf8\nset termoption noenhanced\n"
        "set grid\nset key outside right top vertical Left reverse\n"
        "set multiplot layout 4,1 title " +
        common::gnuplotQuoted("Servo-actuator bench (" + a.mode + ")") +
        "\nset lmargin 12; set rmargin 28\nset xlabel 'time t (s)' offset 0,0.5\nf = 'actuator.csv'\n"
        "set ylabel 'x1 (mm)'\nplot f u 't':(column('x')*1000) w l lw 1.5 t 'piston x1', "
        "f u 't':(column('x_ref')*1000) w l dt 2 t 'reference'\n"
        "set ylabel 'ẋ1 (m/s)'\nplot f u 't':'xdot' w l lw 1.5 t 'piston speed'\n"
        "set ylabel 'f1 (N)'\nplot f u 't':'force' w l lw 1.5 t 'piston force'\n"
        "set ylabel 'i1 (mA)'\nplot f u 't':(column('current')*1000) w steps lw 1.5 t 'valve current'\n"
        "unset multiplot\n";
    fig.width = 1000;
    fig.height = 1000;
    fig.font_size = 9;
    const std::string err = common::writeFigure(fig, a.out);
    if (!err.empty()) std::cerr << "actuator: plot skipped: " << err << "\n";
  }
  std::printf("actuator: %s; max |v| = %.3f m/s, max |F| = %.0f N%s\n",
              r.error.empty() ? "completed" : r.error.c_str(), max_speed, max_force,
              n > 0 ? (", tracking RMS error " + std::to_string(1000 * std::sqrt(rms_error / n)) +
                       " mm").c_str()
                    : "");
  std::printf("actuator: wrote %s/actuator.csv and %s/summary.json\n", a.out.c_str(),
              a.out.c_str());
  return r.error.empty() ? 0 : 1;
}

}  // namespace

void addActuatorCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<ActuatorArgs>();
  CLI::App* cmd = app.add_subcommand("actuator", "Drive one servo-actuator on a test bench");
  cmd->add_option("--model", a->model, "Model YAML file (its hydraulics section)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output directory")->capture_default_str();
  cmd->add_option("--mode", a->mode, "servo (sine reference, Fig. 14), step or sine current")
      ->check(CLI::IsMember({"servo", "step", "sine"}))->capture_default_str();
  cmd->add_option("--current", a->current, "Step value or sine amplitude of the current [A]")
      ->check(realIn(-0.1, 0.1, "A"))->capture_default_str();
  cmd->add_option("--frequency", a->frequency, "Sine frequency [Hz]")
      ->check(realIn(0.0, 1000.0, "Hz"))->capture_default_str();
  cmd->add_option("--amplitude", a->amplitude, "Servo reference amplitude [m]")
      ->check(realIn(0.0, 0.05, "m"))->capture_default_str();
  cmd->add_option("--gain", a->gain, "Servo gain [A/m]")->check(realIn(0.0, 100.0, "A/m"))
      ->capture_default_str();
  cmd->add_option("--step-time", a->step_time, "Step time [s]")
      ->check(realIn(0.0, 3600.0, "s"))->capture_default_str();
  cmd->add_option("--duration", a->rig.duration, "Simulated time [s]")->check(realIn(0.0, 100.0, "s"))
      ->capture_default_str();
  cmd->add_option("--load-mass", a->rig.load_mass, "Load mass [kg]")
      ->check(realIn(0.0, 1000.0, "kg"))->capture_default_str();
  cmd->add_option("--load-stiffness", a->rig.load_stiffness, "Load spring [N/m]")
      ->check(realIn(0.0, 1e8, "N/m"));
  cmd->add_option("--load-force", a->rig.load_force, "Constant force against extension [N]")
      ->check(realIn(-1e5, 1e5, "N"));
  cmd->add_flag("--blocked", a->rig.blocked, "Hold the piston still");
  cmd->add_flag("--plot", a->plot, "Write actuator.png and .svg like Fig. 14 (needs gnuplot)");
  cmd->callback([a, &exit_code] { exit_code = runActuator(*a); });
}

}  // namespace hoptune::app
