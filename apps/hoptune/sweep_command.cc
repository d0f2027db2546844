// `hoptune sweep`: one FSM parameter set at several desired speeds, or a
// gait library's set for each speed (a speed-scheduled controller).
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "controller/fsm_params.h"
#include "hoptune/cli_range.h"
#include "hoptune/commands.h"
#include "common/atomic_file.h"
#include "sim/gait_library.h"
#include "sim/kenken_model.h"
#include "sim/run_output.h"
#include "sim/speed_sweep.h"

namespace hoptune::app {
namespace {

struct SweepArgs {
  std::string model = kDefaultModel;
  std::string params = "studies/fsm_baseline.yaml";
  std::string library;  ///< A gait library's results folder: v_<speed>/best_params.yaml per speed.
  std::vector<double> speeds{0.0, 0.5, 1.0, 1.5};
  double duration = 20.0;
  double drop_height = 0.1;
  std::string out = "out/sweep";
  bool plot = true;
  std::vector<double> snapshots;
};

/// The parameter file of the run at `speed`: --params, or with --library the
/// library's tuned set for exactly that speed (sim/gait_library.h).
std::string paramsFileFor(const SweepArgs& a, double speed) {
  if (a.library.empty()) return a.params;
  return sim::libraryParamsFile(a.library, speed, "--library", resolveDataPath);
}

int runSweep(const SweepArgs& a) {
  const sim::ModelParams model = sim::loadModelParams(resolveDataPath(a.model));
  // The model the library was tuned on, by the hash its study_info.json
  // records (as `hoptune export --study` checks it).
  if (const std::string w = sim::libraryModelWarning(a.library, model, a.model, resolveDataPath);
      !w.empty())
    std::fprintf(stderr, "sweep: %s\n", w.c_str());
  // Every file is read (and validated) before anything is simulated.
  std::vector<std::string> files;
  std::vector<controller::FsmParams> sets;
  for (double v : a.speeds) {
    files.push_back(paramsFileFor(a, v));
    sets.push_back(controller::readFsmParams(resolveDataPath(files.back())));
  }
  sim::InitialCondition ic;
  ic.drop_height = a.drop_height;
  std::vector<sim::SpeedRun> runs(a.speeds.size());
  int done = 0;
  const int n = static_cast<int>(a.speeds.size());
  std::fprintf(stderr, "sweep: %d speeds x %.1f s on %d threads\n", n, a.duration,
               omp_get_max_threads());
#pragma omp parallel for schedule(dynamic)
  for (int i = 0; i < n; ++i) {
    runs[i] = sim::runAtSpeed(model, sets[i], a.speeds[i], a.duration, ic, a.plot);
#pragma omp critical
    std::fprintf(stderr, "sweep: %d/%d done (x_d = %.2f m/s: %s)\n", ++done, n, a.speeds[i],
                 runs[i].metrics.fell ? "fell" : "no fall");
  }
  common::makeDirectories(a.out);
  // sweep.json: how the sweep was made (command line, model, revision, for
  // `hoptune check` to re-run it) and one entry per speed.
  nlohmann::json all = provenanceJson(a.model, model);
  all["runs"] = nlohmann::json::array();
  for (size_t i = 0; i < runs.size(); ++i) {
    const sim::SpeedRun& r = runs[i];
    char name[32];
    std::snprintf(name, sizeof name, "speed_%.2f", r.desired_speed);
    const std::string dir = a.out + "/" + name;
    nlohmann::json extra;
    extra["desired_speed"] = r.desired_speed;
    extra["params_file"] = files[i];
    extra["model_hash"] = sim::modelHash(model);
    extra["metrics"] = sim::metricsJson(r.metrics);
    sim::writeRunOutputs(dir, r.result, extra);
    sim::removeRunPlots(dir);  // the plots below are of this run, or there are none
    if (a.plot) {
      std::string err;
      const std::string speed_text = std::string(name).substr(6);
      sim::RunPlotInfo plot_info;
      plot_info.title = "FSM controller, desired speed " + speed_text + " m/s";
      plot_info.desired_speed = r.desired_speed;
      if (!sim::writeRunPlots(dir, r.result, plot_info, &err))
        std::cerr << "sweep: plots skipped: " << err << "\n";
      if (!a.snapshots.empty() &&
          !sim::writeStickFigures(dir, sim::KenkenModel(model), r.result.samples, a.snapshots,
                                  "FSM stride, desired speed " + speed_text + " m/s", &err))
        std::cerr << "sweep: stick figures skipped: " << err << "\n";
    }
    all["runs"].push_back({{"desired_speed", r.desired_speed},
                           {"params_file", files[i]},
                           {"metrics", sim::metricsJson(r.metrics)}});
  }
  const std::string table = sim::speedTable(runs);
  common::writeFileAtomic(a.out + "/table.md", table);
  common::writeFileAtomic(a.out + "/sweep.json", all.dump(2) + "\n");
  std::printf("%s", table.c_str());
  std::printf("sweep: wrote %s/table.md, sweep.json and one folder per speed\n", a.out.c_str());
  return 0;
}

}  // namespace

void addSweepCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run one FSM parameter set, or a gait library's set per speed, at several speeds");
  cmd->add_option("--model", a->model, "Model YAML file")->capture_default_str();
  CLI::Option* params =
      cmd->add_option("--params", a->params, "FSM parameter YAML")->capture_default_str();
  cmd->add_option("--library", a->library,
                  "A gait library's results folder (hoptune study with several speeds): each "
                  "speed runs the library's tuned set for it, DIR/v_<speed>/best_params.yaml")
      ->excludes(params);
  cmd->add_option("--speeds", a->speeds, "Desired speeds [m/s], one or more: --speeds 0.5 1.0 1.5")
      ->expected(1, 100)
      ->check(desiredSpeed());
  cmd->add_option("--duration", a->duration, "Simulated time per speed [s]")
      ->check(realIn(0.1, 3600.0, "s"))->capture_default_str();
  cmd->add_option("--drop-height", a->drop_height, "Initial drop [m]")
      ->check(realIn(0.0, 1.0, "m"))->capture_default_str();
  cmd->add_option("--out", a->out, "Output directory")->capture_default_str();
  cmd->add_option("--snapshots", a->snapshots, "Stick-figure times [s]")->check(realIn(0.0, 3600.0, "s"));
  cmd->add_flag("!--no-plot", a->plot, "Skip time series and plots");
  cmd->callback([a, &exit_code] { exit_code = runSweep(*a); });
}

}  // namespace hoptune::app
