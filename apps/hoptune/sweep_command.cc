// `hoptune sweep`: one FSM parameter set at several desired speeds.
#include <omp.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "controller/fsm_params.h"
#include "hoptune/commands.h"
#include "sim/atomic_file.h"
#include "sim/run_output.h"
#include "sim/speed_sweep.h"

namespace hoptune::app {
namespace {

struct SweepArgs {
  std::string model = kDefaultModel;
  std::string params = "studies/fsm_baseline.yaml";
  std::vector<double> speeds{0.0, 0.5, 1.0, 1.5};
  double duration = 20.0;
  double drop_height = 0.1;
  std::string out = "out/sweep";
  bool plot = true;
  std::vector<double> snapshots;
};

int runSweep(const SweepArgs& a) {
  const sim::ModelParams model = sim::loadModelParams(resolveDataPath(a.model));
  const controller::FsmParams params = controller::readFsmParams(resolveDataPath(a.params));
  sim::InitialCondition ic;
  ic.drop_height = a.drop_height;
  std::vector<sim::SpeedRun> runs(a.speeds.size());
  int done = 0;
  const int n = static_cast<int>(a.speeds.size());
  std::fprintf(stderr, "sweep: %d speeds x %.1f s on %d threads\n", n, a.duration,
               omp_get_max_threads());
#pragma omp parallel for schedule(dynamic)
  for (int i = 0; i < n; ++i) {
    runs[i] = sim::runAtSpeed(model, params, a.speeds[i], a.duration, ic, a.plot);
#pragma omp critical
    std::fprintf(stderr, "sweep: %d/%d done (x_d = %.2f m/s: %s)\n", ++done, n, a.speeds[i],
                 runs[i].metrics.fell ? "fell" : "no fall");
  }
  sim::makeDirectories(a.out);
  nlohmann::json all = nlohmann::json::array();
  for (const auto& r : runs) {
    char name[32];
    std::snprintf(name, sizeof name, "speed_%.2f", r.desired_speed);
    const std::string dir = a.out + "/" + name;
    nlohmann::json extra;
    extra["desired_speed"] = r.desired_speed;
    extra["params_file"] = a.params;
    extra["model_hash"] = sim::modelHash(model);
    extra["metrics"] = sim::metricsJson(r.metrics);
    sim::writeRunOutputs(dir, r.result, extra);
    if (a.plot) {
      std::string err;
      if (!sim::writeRunPlots(dir, "FSM controller, desired speed " + std::string(name).substr(6) + " m/s", &err))
        std::cerr << "sweep: plots skipped: " << err << "\n";
      if (!a.snapshots.empty() &&
          !sim::writeStickFigures(dir + "/stick_figures.png", model, r.result.samples,
                                  a.snapshots, "FSM stride, desired speed " + std::string(name).substr(6) + " m/s", &err))
        std::cerr << "sweep: stick figures skipped: " << err << "\n";
    }
    all.push_back({{"desired_speed", r.desired_speed}, {"metrics", sim::metricsJson(r.metrics)}});
  }
  const std::string table = sim::speedTable(runs);
  sim::writeFileAtomic(a.out + "/table.md", table);
  sim::writeFileAtomic(a.out + "/sweep.json", all.dump(2) + "\n");
  std::printf("%s", table.c_str());
  std::printf("sweep: wrote %s/table.md, sweep.json and one folder per speed\n", a.out.c_str());
  return 0;
}

}  // namespace

void addSweepCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run one FSM parameter set at several speeds");
  cmd->add_option("--model", a->model, "Model YAML file")->capture_default_str();
  cmd->add_option("--params", a->params, "FSM parameter YAML")->capture_default_str();
  cmd->add_option("--speeds", a->speeds, "Desired speeds [m/s]")->expected(1, 100);
  cmd->add_option("--duration", a->duration, "Simulated time per speed [s]")
      ->check(CLI::Range(0.1, 3600.0))->capture_default_str();
  cmd->add_option("--drop-height", a->drop_height, "Initial drop [m]")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--out", a->out, "Output directory")->capture_default_str();
  cmd->add_option("--snapshots", a->snapshots, "Stick-figure times [s]");
  cmd->add_flag("!--no-plot", a->plot, "Skip time series and plots");
  cmd->callback([a, &exit_code] { exit_code = runSweep(*a); });
}

}  // namespace hoptune::app
