// `hoptune poincare`: limit-cycle and Floquet analysis of a gait on the
// flight-apex Poincaré section.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <omp.h>

#include "common/gnuplot.h"
#include "common/progress.h"
#include "common/text.h"
#include "controller/fsm_params.h"
#include "hoptune/cli_range.h"
#include "hoptune/commands.h"
#include "parallel/rank_folder.h"
#include "optimize/kenken_return_map.h"
#include "poincare/attractor_basin.h"
#include "poincare/map_pool.h"
#include "poincare/poincare.h"
#include "optimize/gait_basin.h"
#include "optimize/gait_stability.h"
#include "optimize/result_folder.h"
#include "optimize/study.h"
#include "optimize/study_runner.h"
#include "poincare/poincare_plots.h"
#include "common/atomic_file.h"
#include "sim/run_output.h"
#include "sim/controller_state_json.h"
#include "sim/kenken_model.h"
#include "sim/stride_map.h"

namespace hoptune::app {
namespace {

struct PoincareArgs {
  std::string model = kDefaultModel;
  std::string params = "studies/fsm_baseline.yaml";
  double speed = std::numeric_limits<double>::quiet_NaN();
  std::string out = "out/poincare";
  // The defaults are the analysis that works on Kenken's tuned gaits (the
  // committed fast gait, the gait library and the quick start's tiny study
  // use it): the reduced-map regression, settled for 20 apexes at accuracy
  // 1e-6, a cloud of 12 pairs up the amplitude ladder 0.05, 0.1, 0.2 and a
  // second cloud of 24 pairs for an undecided interval. Newton's method
  // needs a map that is smooth to 1e-5 of the scales, which the sampled
  // controller's jumps break on most of these gaits (docs/studies.md).
  int settle = 20;
  double accuracy = 1e-6;
  double epsilon = 1e-5;
  int newton = 3;
  std::string method = "regression";  ///< Checked by CLI11 against toString(StabilityMethod).
  int orbit = 8;
  poincare::RegressionOptions regression = [] {
    poincare::RegressionOptions r = optimize::GaitStabilityOptions::kenkenRegressionDefaults();
    r.pairs = 12;
    return r;
  }();
  std::vector<double> amplitudes{0.05, 0.1, 0.2};  ///< --regression-amplitude: one, or a ladder
  int pairs_undecided = 24;                        ///< --regression-pairs-undecided
  std::string sweep;
  int basin = 0;
  int basin_strides = 12;
  double basin_tolerance = 1e-2;
  std::vector<std::string> basin_states = {"phi", "z",   "q1",  "q2",  "q3", "phid",
                                           "xd",  "zd",  "q1d", "q2d", "q3d"};
  // The Monte-Carlo basin (--basin-starts); it shares --basin-strides (K),
  // --basin-tolerance (returned) and --basin-states (distances) with the grid.
  int basin_starts = 0;
  std::uint64_t basin_seed = 1;
  std::string basin_spread = "z=0.01,xd=0.1,phi=0.05,phid=0.5";
  int basin_period_max = 8;
  double basin_recurrence = 0.01;
  double basin_envelope_margin = 0;
  std::vector<std::string> basin_plot_axes = {"xd", "z"};
  std::string study;  ///< --study DIR: the stability settings a result was analysed with.
  int threads = 0;    ///< --threads; 0: OMP_NUM_THREADS or every core.
  /// The study's analysis options, when --study is given.
  std::optional<optimize::GaitStabilityOptions> from_study;
};

/// The flags that set what --study takes from the study's stability
/// section; given together with --study they would be silently ignored.
const std::vector<std::string>& studySettingFlags() {
  static const std::vector<std::string> flags = {
      "--settle", "--accuracy", "--epsilon", "--newton", "--method", "--orbit",
      "--regression-amplitude", "--regression-pairs", "--regression-pairs-undecided",
      "--regression-seed", "--regression-states", "--regression-min-explained",
      "--regression-lead", "--regression-strides", "--regression-horizon"};
  return flags;
}

/// --study DIR: a study's results folder, or one speed folder of a gait
/// library (its study.yaml is one level up). Sets the parameter file (the
/// folder's best_params.yaml unless --params is given), the model (the
/// study's unless --model is given) and the analysis options of the study's
/// stability section (optimize::gaitStabilityOptions, as the study's own
/// report used them).
void applyStudy(const CLI::App& cmd, PoincareArgs& a) {
  for (const std::string& flag : studySettingFlags())
    if (cmd.count(flag) > 0)
      throw CLI::ValidationError(flag, "is taken from the study's stability section with "
                                       "--study; drop one of the two");
  const std::string dir = resolveDataPath(a.study);
  const optimize::Study study =
      optimize::loadStudy(optimize::resultStudyFile(dir), resolveDataPath);
  if (cmd.count("--params") == 0)
    a.params = optimize::resultBestParams(dir, "--study DIR/v_<speed>");
  if (cmd.count("--model") == 0) a.model = study.model_file;
  a.from_study = optimize::gaitStabilityOptions(study, true);
}

optimize::GaitStabilityOptions options(const PoincareArgs& a, bool full) {
  if (a.from_study) {
    optimize::GaitStabilityOptions o = *a.from_study;
    o.step_study = full;
    o.check_decay = full;
    return o;
  }
  optimize::GaitStabilityOptions o;
  o.accuracy = a.accuracy;
  o.settle = a.settle;
  o.epsilon = a.epsilon;
  o.newton = a.newton;
  o.step_study = full;
  o.check_decay = full;
  o.method = *optimize::parseStabilityMethod(a.method);
  o.orbit = a.orbit;
  o.regression = a.regression;
  o.regression.amplitude = a.amplitudes.front();
  if (a.amplitudes.size() > 1) o.amplitudes = a.amplitudes;
  o.pairs_undecided = a.pairs_undecided;
  return o;
}

optimize::GaitStability analyze(const sim::ModelParams& model, const controller::FsmParams& params,
                                double speed, const PoincareArgs& a, bool full) {
  optimize::GaitStabilityOptions o = options(a, full);
  char label[48];
  std::snprintf(label, sizeof label, "poincare v=%.2f", speed);
  common::ProgressLine line(label);
  o.monitor = optimize::progressMonitor(line);
  if (o.method == optimize::StabilityMethod::kRegression)
    std::fprintf(stderr,
                 "poincare: x_d = %.2f m/s: settling (%d apexes), orbit (%d), regression cloud "
                 "(%s pairs, amplitude %g%s, %d threads)\n",
                 speed, o.settle, o.orbit,
                 o.regression.pairs > 0 ? std::to_string(o.regression.pairs).c_str() : "auto",
                 o.regression.amplitude, o.amplitudes.size() > 1 ? " and up the ladder" : "",
                 omp_get_max_threads());
  else
    std::fprintf(stderr,
                 "poincare: x_d = %.2f m/s: settling (%d apexes), Newton (%d), Jacobians "
                 "(%d threads)\n",
                 speed, o.settle, o.newton, omp_get_max_threads());
  return optimize::analyzeGait(model, params, speed, o);
}

/// Basin of attraction over apex height, forward speed and pitch offsets;
/// the table of every start, and a plot of the zero-pitch-offset slice.
void writeBasin(const sim::ModelParams& model, controller::FsmParams params, double speed,
                const optimize::GaitStability& g, const PoincareArgs& a) {
  params.xdot_d = speed;
  auto map = std::make_shared<const sim::KenkenStrideMap>(model, params, options(a, false).accuracy);
  const double phase = g.start.clock_phase;
  poincare::MapPool pool([map, phase] {
    return std::make_unique<optimize::KenkenReturnMap>(map, phase);
  });
  poincare::BasinOptions bo;
  const int n = a.basin;
  bo.axes = {{"z", -0.03, 0.03, n}, {"xd", -0.3, 0.3, n}, {"phi", -0.1, 0.1, n | 1}};
  bo.max_strides = a.basin_strides;
  // Recovered: every state of --basin-states within --basin-tolerance of its
  // scale (default: every plant state within 1 %).
  bo.tolerance = a.basin_tolerance;
  bo.distance_states = a.basin_states;
  std::fprintf(stderr, "poincare: basin, %d x %d x %d starts, up to %d strides each\n", n, n,
               n | 1, bo.max_strides);
  common::ProgressLine line("poincare basin");
  pool.setMonitor(optimize::progressMonitor(line));
  const poincare::BasinTable t = poincare::estimateBasin(pool, g.report.fixed_point.x, bo);
  line.finish();
  if (pool.stopped())
    throw common::StopRequested("the stability report is in " + a.out +
                                "; the basin was not finished, so basin.csv/json are not written");
  poincare::writeBasinCsv(t, a.out + "/basin.csv");
  common::writeFileAtomic(a.out + "/basin.json",
                       poincare::toJson(t, sim::KenkenStrideMap::names()).dump(2) + "\n");
  poincare::BasinTable slice = t;
  slice.axes = {t.axes[0], t.axes[1]};
  slice.points.clear();
  for (const auto& p : t.points)
    if (std::abs(p.offsets[2]) < 1e-12) slice.points.push_back({{p.offsets[0], p.offsets[1]}, p.recovered, p.strides, p.final_distance, p.failure});
  poincare::countOutcomes(slice);  // the slice's own counts, which the plot title reports
  poincare::writeBasinPlot(slice, a.out, "basin",
                           "Basin, zero pitch offset: recovered within " +
                               std::to_string(bo.max_strides) + " strides");
  std::printf("poincare: basin: %d of %zu starts recovered, %d fell\n", t.recovered,
              t.points.size(), t.failed);
}

/// The Monte-Carlo basin's options from the flags; throws a
/// CLI::ValidationError naming the flag (checked before anything runs).
poincare::AttractorBasinOptions monteCarloOptions(const PoincareArgs& a) {
  poincare::AttractorBasinOptions o;
  o.starts = a.basin_starts;
  o.seed = a.basin_seed;
  try {
    o.spread = poincare::parseSpread(a.basin_spread);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("--basin-spread", e.what());
  }
  o.strides = a.basin_strides;
  o.period_max = a.basin_period_max;
  o.return_tolerance = a.basin_tolerance;
  o.recurrence_tolerance = a.basin_recurrence;
  o.distance_states = a.basin_states;
  try {
    optimize::checkKenkenBasinOptions(o, a.basin_plot_axes, "basin");
  } catch (const std::invalid_argument& e) {
    // The flag the refused value came from.
    const std::string m = e.what();
    const char* flag = m.find("plot axis") != std::string::npos       ? "--basin-plot-axes"
                       : m.find("distance state") != std::string::npos ? "--basin-states"
                       : m.find("strides") != std::string::npos        ? "--basin-strides"
                                                                        : "--basin-spread";
    throw CLI::ValidationError(flag, m);
  }
  return o;
}

/// Monte-Carlo basin with attractor classification (--basin-starts): random
/// starts around the analysed point, each classified after up to K strides,
/// written beside the stability report (optimize/gait_basin.h).
void writeMonteCarloBasin(const sim::ModelParams& model, const controller::FsmParams& params,
                          double speed, const optimize::GaitStability& g, const PoincareArgs& a) {
  const poincare::AttractorBasinOptions bo = monteCarloOptions(a);
  const double accuracy = options(a, false).accuracy;
  std::fprintf(stderr, "poincare: basin (Monte Carlo), %d starts within %s, up to %d strides each\n",
               bo.starts, a.basin_spread.c_str(), bo.strides);
  common::ProgressLine line("poincare basin (Monte Carlo)");
  const optimize::GaitBasin b = optimize::runGaitBasin(
      model, params, speed, accuracy, g, bo, a.basin_envelope_margin, optimize::progressMonitor(line));
  line.finish();
  if (b.basin.stopped)
    throw common::StopRequested("the stability report is in " + a.out +
                                "; the Monte-Carlo basin was not finished and is not written");
  const std::string plot_error = optimize::writeGaitBasin(b, model, params, speed, accuracy, g,
                                                          a.basin_plot_axes, a.params, a.out);
  if (!plot_error.empty()) std::cerr << "poincare: " << plot_error << "\n";
  std::istringstream lines(optimize::gaitBasinSummary(b));
  std::string text;
  for (bool first = true; std::getline(lines, text); first = false)
    std::printf("poincare: %s%s\n", first ? "basin (Monte Carlo), " : "", text.c_str());
}

int runPoincare(PoincareArgs a) {
  common::installStopHandler();
  // Under mpirun rank 0 writes --out; the other ranks run into a scratch
  // copy of it (parallel/rank_folder.h).
  const parallel::RankFolder folder(a.out);
  a.out = folder.path();
  if (a.basin_starts > 0) monteCarloOptions(a);  // refused before anything runs
  if (std::find(a.regression.states.begin(), a.regression.states.end(), "all") !=
      a.regression.states.end())
    a.regression.states.clear();
  // A ladder must ascend; refused here, before anything is simulated.
  optimize::checkAmplitudeLadder(a.amplitudes, "--regression-amplitude");
  optimize::checkSecondCloud(a.regression.pairs, a.pairs_undecided, "--regression-pairs",
                             "--regression-pairs-undecided");
  const sim::ModelParams model = sim::loadModelParams(resolveDataPath(a.model));
  const controller::FsmParams params = controller::readFsmParams(resolveDataPath(a.params));
  common::makeDirectories(a.out);
  if (!a.sweep.empty()) {
    double lo, hi, step;
    char c1, c2;
    std::istringstream in(a.sweep);
    if (!(in >> lo >> c1 >> hi >> c2 >> step) || c1 != ':' || c2 != ':' || step <= 0 || hi < lo)
      throw std::runtime_error("--sweep '" + a.sweep + "' must be LO:HI:STEP with STEP > 0");
    std::ostringstream table;
    std::vector<double> speeds, radii;
    std::vector<bool> cycles;
    table << "| ẋ_d [m/s] | spectral radius | verdict | period [s] | residual | note |\n"
          << "|---|---|---|---|---|---|\n";
    // sweep.json: the command line, model and revision (for `hoptune check`)
    // and one entry per speed.
    nlohmann::json rows = provenanceJson(a.model, model);
    rows["runs"] = nlohmann::json::array();
    bool stopped = false;
    for (double v = lo; v <= hi + 1e-9 && !stopped; v += step) {
      const optimize::GaitStability r = analyze(model, params, v, a, false);
      // A stopped speed is left out: the files hold the speeds finished.
      if ((stopped = r.stopped)) break;
      const double rho = r.ok ? r.report.floquet.spectral_radius : NAN;
      table << "| " << v << " | " << (r.ok ? std::to_string(rho) : "–") << " | "
            << (r.ok ? poincare::toString(r.report.floquet.verdict) : "–") << " | "
            << (r.ok ? std::to_string(r.report.fixed_point.period) : "–") << " | "
            << (r.ok ? std::to_string(r.residual()) : "–") << " | "
            << (r.ok && !r.hasCycle(1e-3) && r.method != optimize::StabilityMethod::kRegression
                    ? r.noCycleReason(1e-3) + ": the radius is that of the last settled point"
                    : r.noCycleReason(1e-3))
            << " |\n";
      speeds.push_back(v);
      radii.push_back(rho);
      cycles.push_back(r.ok && r.hasCycle(1e-3));
      rows["runs"].push_back(
          {{"speed", v}, {"ok", r.ok}, {"failure", r.failure},
           {"spectral_radius", r.ok ? nlohmann::json(rho) : nlohmann::json(nullptr)},
           {"residual", r.ok ? nlohmann::json(r.residual()) : nlohmann::json(nullptr)}});
    }
    common::writeFileAtomic(a.out + "/sweep.md", table.str());
    common::writeFileAtomic(a.out + "/sweep.json", rows.dump(2) + "\n");
    // sweep.dat, .gp, .png, .svg; a log axis when the radii span decades.
    const poincare::PlotResult plot = poincare::writeSweepPlot(speeds, radii, cycles, a.out);
    if (!plot.ok) std::cerr << "poincare: sweep plot: " << plot.message << "\n";
    std::printf("%s", table.str().c_str());
    if (stopped)
      throw common::StopRequested("sweep.md/json/dat in " + a.out +
                                  " hold the speeds finished before the stop");
    return 0;
  }
  const double speed = std::isnan(a.speed) ? params.xdot_d : a.speed;
  const optimize::GaitStability r = analyze(model, params, speed, a, true);
  optimize::writeStabilityReport(r, model, params, options(a, true), a.params, a.model, a.out,
                                 provenanceJson(a.model, model));
  if (r.stopped)
    throw common::StopRequested("partial report (" + r.stopped_phase + " not finished) in " +
                                a.out + "/stability.md and stability.json");
  if (r.ok) {
    std::printf("poincare: %s, spectral radius %.4f, period %.4f s, residual %.2g\n",
                poincare::toString(r.report.floquet.verdict), r.report.floquet.spectral_radius,
                r.report.fixed_point.period, r.report.fixed_point.residual);
    if (r.method == optimize::StabilityMethod::kRegression)
      std::printf("poincare: regression over %d strides: %.0f %% interval of the radius [%.4f, %.4f]\n",
                  r.regression.evaluations, 100 * r.regression.confidence, r.regression.radius_lower,
                  r.regression.radius_upper);
    if (r.first_pairs > 0)
      std::printf("poincare: (the first cloud of %d pairs was undecided: [%.4f, %.4f]; these are "
                  "the %d-pair cloud's)\n",
                  r.first_pairs, r.first_lower, r.first_upper, r.regression.pairs);
    if (a.basin > 0) writeBasin(model, params, speed, r, a);
    if (a.basin_starts > 0) writeMonteCarloBasin(model, params, speed, r, a);
  } else {
    std::printf("poincare: analysis failed: %s\n", r.failure.c_str());
  }
  std::printf("poincare: wrote %s/stability.json and stability.md\n", a.out.c_str());
  return r.ok ? 0 : 1;
}

}  // namespace

void addPoincareCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<PoincareArgs>();
  CLI::App* cmd = app.add_subcommand("poincare", "Limit cycle and Floquet multipliers of a gait");
  cmd->add_option("--model", a->model, "Model YAML file")->capture_default_str();
  cmd->add_option("--params", a->params, "FSM parameter YAML")->capture_default_str();
  cmd->add_option("--speed", a->speed, "Desired speed, overrides xdot_d [m/s]")
      ->check(desiredSpeed());
  cmd->add_option("--out", a->out, "Output directory")->capture_default_str();
  cmd->add_option("--settle", a->settle, "Apexes simulated before the analysis")
      ->check(wholeIn(1, 200))->capture_default_str();
  cmd->add_option("--accuracy", a->accuracy, "Integrator accuracy of the map")
      ->check(realIn(1e-12, 1e-3, ""))->capture_default_str();
  cmd->add_option("--epsilon", a->epsilon, "Relative finite-difference step")
      ->check(realIn(1e-9, 1e-2, ""))->capture_default_str();
  cmd->add_option("--newton", a->newton, "Newton iterations on P(x) - x")
      ->check(wholeIn(0, 50))->capture_default_str();
  cmd->add_option("--method", a->method,
                  "newton: Newton and a central-difference Jacobian; regression: least-squares "
                  "fit over a cloud of perturbed strides (for a map that jumps by a sample)")
      ->check(CLI::IsMember({"newton", "regression"}))
      ->capture_default_str();
  cmd->add_option("--orbit", a->orbit, "Strides averaged for the regression's centre")
      ->check(wholeIn(2, 200, "strides"))
      ->capture_default_str();
  cmd->add_option("--regression-amplitude", a->amplitudes,
                  "Half-width of the regression cloud, in units of each state's scale; several "
                  "(ascending): the first whose fit is adequate is used")
      ->check(realIn(1e-6, 10.0, "scales"))
      ->capture_default_str();
  cmd->add_option("--regression-pairs", a->regression.pairs,
                  "Antithetic pairs of starts (0: twice the fitted coordinates)")
      ->check(wholeIn(0, 100000, "pairs"))
      ->capture_default_str();
  cmd->add_option("--regression-pairs-undecided", a->pairs_undecided,
                  "Pairs of a second cloud when the first one's radius interval contains 1 "
                  "(0: off; else more than --regression-pairs)")
      ->check(wholeIn(0, 100000, "pairs"))
      ->capture_default_str();
  cmd->add_option("--regression-seed", a->regression.seed, "Seed of the regression cloud")
      ->capture_default_str();
  cmd->add_option("--regression-states", a->regression.states,
                  "States of the reduced map (default: body apex state and the controller's "
                  "stride memory; 'all': every state the section does not fix)")
      ->check(CLI::IsMember([] {
        auto v = sim::KenkenStrideMap::names();
        v.push_back("all");
        return v;
      }()))
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--regression-min-explained", a->regression.min_explained,
                  "Fraction of each fitted state's variance the fit must explain for a verdict")
      ->check(realIn(0.0, 0.999, ""))
      ->capture_default_str();
  cmd->add_option("--regression-lead", a->regression.lead,
                  "Strides each start runs before its first fitted pair")
      ->check(wholeIn(0, 20, "strides"))
      ->capture_default_str();
  cmd->add_option("--regression-strides", a->regression.strides,
                  "Fitted stride pairs per start after the lead")
      ->check(wholeIn(1, 20, "strides"))
      ->capture_default_str();
  cmd->add_option("--regression-horizon", a->regression.horizon,
                  "Strides h each fitted pair spans: the fit is of the h-stride map, and the "
                  "radius reported is its h-th root (per stride)")
      ->check(wholeIn(1, 20, "strides"))
      ->capture_default_str();
  cmd->add_option("--sweep", a->sweep, "LO:HI:STEP: spectral radius against desired speed");
  cmd->add_option("--basin", a->basin,
                  "Basin estimate on an N x N x N grid of apex height (±3 cm), speed (±0.3 m/s) "
                  "and pitch (±0.1 rad) offsets; 0: off")
      ->check(wholeIn(0, 15, "points per axis"))->capture_default_str();
  cmd->add_option("--basin-strides", a->basin_strides, "Strides a basin start may take to recover")
      ->check(wholeIn(1, 100, "strides"))->capture_default_str();
  cmd->add_option("--basin-tolerance", a->basin_tolerance,
                  "Recovered: each --basin-states state within this fraction of its scale")
      ->check(realIn(1e-6, 1.0, ""))->capture_default_str();
  cmd->add_option("--basin-states", a->basin_states,
                  "States the recovery distance is measured over (comma list of section names, "
                  "e.g. z,xd,phi,phid for the gait without the swinging leg's rates)")
      ->delimiter(',')
      ->check(CLI::IsMember(sim::KenkenStrideMap::names()))
      ->capture_default_str();
  cmd->add_option("--basin-starts", a->basin_starts,
                  "Monte-Carlo basin: N seeded random starts around the analysed point, each "
                  "classified after up to --basin-strides strides as returned (within "
                  "--basin-tolerance over --basin-states), on another periodic orbit, "
                  "wandering or fell; 0: off")
      ->check(wholeIn(0, 100000, "starts"))->capture_default_str();
  cmd->add_option("--basin-seed", a->basin_seed, "Seed of the Monte-Carlo starts")
      ->capture_default_str();
  cmd->add_option("--basin-spread", a->basin_spread,
                  "Monte-Carlo starts: offsets uniform within ±HALF_WIDTH per state, "
                  "STATE=HALF_WIDTH,... [units of the states]")
      ->capture_default_str();
  cmd->add_option("--basin-period-max", a->basin_period_max,
                  "Longest period k of an orbit the Monte-Carlo basin looks for (needs "
                  "--basin-strides >= 2k)")
      ->check(wholeIn(1, 50, "strides"))->capture_default_str();
  cmd->add_option("--basin-recurrence", a->basin_recurrence,
                  "Periodic: the last two periods repeat within this fraction of the scales "
                  "over --basin-states (keep it above the map's stride-to-stride jitter and "
                  "below --basin-tolerance; see the wandering class's closest residual)")
      ->check(realIn(1e-9, 1.0, ""))->capture_default_str();
  cmd->add_option("--basin-envelope-margin", a->basin_envelope_margin,
                  "With M > 0, raise --basin-tolerance to M x the gait's own excursion over 8 "
                  "unperturbed strides when that is larger: 'returned' then means back within "
                  "the gait's stride-to-stride variation (0: the tolerance as given)")
      ->check(realIn(0.0, 100.0, ""))->capture_default_str();
  cmd->add_option("--basin-plot-axes", a->basin_plot_axes,
                  "Two --basin-spread states the Monte-Carlo plot shows the starts on")
      ->delimiter(',')
      ->expected(1, 2)
      ->capture_default_str();
  cmd->add_option("--study", a->study,
                  "A study's results folder (or a speed folder of a gait library): analyse its "
                  "best set with the stability settings of its study.yaml");
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(wholeIn(1, 256, "threads"));
  cmd->callback([cmd, a, &exit_code] {
    if (a->threads > 0) omp_set_num_threads(a->threads);
    // The Monte-Carlo basin confirms a period k over the last 2k strides:
    // without --basin-strides it runs long enough for --basin-period-max
    // (16 strides for the default 8) instead of refusing the grid's 12.
    if (a->basin_starts > 0 && cmd->count("--basin-strides") == 0)
      a->basin_strides = std::max(a->basin_strides, 2 * a->basin_period_max);
    if (!a->study.empty()) applyStudy(*cmd, *a);
    exit_code = runPoincare(*a);
  });
}

}  // namespace hoptune::app
