// `hoptune bench`: simulator throughput, reported as medians of repeated runs.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cstdio>
#include <memory>
#include <vector>

#include "hoptune/cli_range.h"
#include "hoptune/commands.h"
#include "controller/fsm_params.h"
#include "poincare/jacobian.h"
#include "optimize/kenken_return_map.h"
#include "poincare/map_pool.h"
#include "optimize/study.h"
#include "optimize/study_runner.h"
#include "sim/fsm_source.h"
#include "sim/build_info.h"
#include "sim/input_schedule.h"
#include "sim/kenken_model.h"
#include "sim/simulation.h"

namespace hoptune::app {
namespace {

struct BenchArgs {
  std::string model = kDefaultModel;
  std::string params = "studies/fsm_baseline.yaml";
  int repeats = 3;
  double duration = 5.0;
  bool jacobian = false;
  std::string study;
  int candidates = 8;
  std::string scheme = "model";  ///< model, sampled, rkm or both.
  std::string only_case;         ///< drop, sine or fsm; empty for all.
};

double median(std::vector<double> v);

/// Evaluations per second of a study's candidate evaluator on 1 and on 2
/// threads, over the same batch of candidates (the study's start point and
/// deterministic perturbations of it), and the parallel efficiency.
void benchStudy(const BenchArgs& a) {
  const optimize::Study study = optimize::loadStudy(resolveDataPath(a.study), resolveDataPath);
  const sim::ModelParams model = sim::loadModelParams(resolveDataPath(study.model_file));
  const controller::FsmParams start = controller::readFsmParams(resolveDataPath(study.start_file));
  std::vector<double> u0;
  for (const auto& p : study.parameters) u0.push_back(p.initial);
  u0 = optimize::toUnit(study, u0);
  std::vector<controller::FsmParams> batch;
  for (int k = 0; k < a.candidates; ++k) {
    std::vector<double> u = u0;
    // A fixed pattern of ±0.02 offsets: different candidates, reproducible.
    for (size_t i = 0; i < u.size(); ++i) u[i] = std::clamp(u[i] + 0.02 * (((k + i) % 3) - 1.0), 0.0, 1.0);
    batch.push_back(optimize::applyValues(study, start, optimize::toPhysical(study, u)));
  }
  const optimize::CandidateEvaluator ev(
      study, start, optimize::makeScenarios(model, study, study.speeds.front(), study.ensemble));
  const int tasks = a.candidates * static_cast<int>(ev.scenarios().size());
  std::vector<double> rate;
  std::vector<double> costs[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    std::vector<double> times;
    for (int r = 0; r < a.repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto scores = ev.evaluate(batch);
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      costs[threads - 1].clear();
      for (const auto& c : scores) costs[threads - 1].push_back(c.cost);
    }
    rate.push_back(a.candidates / median(times));
    std::printf("%-28s %9.3f evaluations/s on %d thread%s (median of %d batches of %d candidates, "
                "%d simulations of %.0f s each)\n",
                "study evaluator", rate.back(), threads, threads > 1 ? "s" : "", a.repeats,
                a.candidates, tasks, study.duration);
  }
  std::printf("%-28s %9.2f x speed-up, parallel efficiency %.0f %%; costs identical on 1 and 2 "
              "threads: %s\n",
              "", rate[1] / rate[0], 50.0 * rate[1] / rate[0],
              costs[0] == costs[1] ? "yes" : "NO");
}

/// Wall time of one central-difference Jacobian of the apex map (2n stride
/// simulations at analysis accuracy) on 1 and on 2 threads.
void benchJacobian(const sim::ModelParams& params, controller::FsmParams fsm) {
  fsm.xdot_d = 0.0;  // hopping in place reaches its first apex reliably
  auto map = std::make_shared<const sim::KenkenStrideMap>(params, fsm, 1e-9);
  const sim::StrideResult start = map->converge(sim::InitialCondition{}, 1);
  if (!start.ok) {
    std::printf("jacobian: no apex to start from: %s\n", start.reason.c_str());
    return;
  }
  const ::Eigen::VectorXd x = optimize::toEigen(start.next.x);
  const double phase = start.next.clock_phase;
  std::vector<double> times;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    poincare::MapPool pool(
        [map, phase] { return std::make_unique<optimize::KenkenReturnMap>(map, phase); });
    const auto t0 = std::chrono::steady_clock::now();
    const poincare::JacobianResult j = poincare::finiteDifferenceJacobian(pool, x, 1e-5);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::printf("%-28s %9.1f s on %d thread%s (%d strides at accuracy 1e-9, %s)\n",
                "apex-map Jacobian", times.back(), threads, threads > 1 ? "s" : "",
                j.evaluations, j.ok ? "ok" : j.failure.c_str());
  }
  std::printf("%-28s %9.2f x speed-up, parallel efficiency %.0f %%\n", "", times[0] / times[1],
              50.0 * times[0] / times[1]);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Makes a fresh input source for each repeat (controllers carry state).
using SourceFactory = std::function<std::unique_ptr<sim::InputSource>()>;

void benchCase(const char* name, const sim::ModelParams& params, const SourceFactory& make,
               const BenchArgs& a) {
  std::vector<double> rtf, steps, evals, us_per_eval;
  std::string end;
  for (int k = 0; k < a.repeats; ++k) {
    sim::KenkenModel model(params);
    std::unique_ptr<sim::InputSource> source = make ? make() : nullptr;
    sim::RunOptions opt;
    opt.duration = a.duration;
    opt.record = false;
    opt.stop_on_fall = false;
    const auto r = sim::runSimulation(model, source.get(), opt);
    const double T = std::max(1e-9, r.summary.duration_simulated);
    rtf.push_back(r.summary.realtime_factor);
    steps.push_back(r.summary.steps / T);
    evals.push_back(r.summary.realizations / T);
    us_per_eval.push_back(r.summary.realizations > 0
                              ? 1e6 * r.summary.wall_time / r.summary.realizations
                              : 0.0);
    end = sim::toString(r.summary.end);
  }
  std::printf("%-28s %-8s %10.3f %12.0f %16.0f %10.2f   (%s, median of %d)\n", name,
              sim::toString(params.simulation.integrator), median(rtf), median(steps),
              median(evals), median(us_per_eval), end.c_str(), a.repeats);
}

}  // namespace

void addBenchCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure simulator throughput (not a test)");
  cmd->add_option("--model", a->model, "Model YAML file")->capture_default_str();
  cmd->add_option("--params", a->params, "FSM parameters for the closed-loop case")
      ->capture_default_str();
  cmd->add_flag("--jacobian", a->jacobian, "Also time one apex-map Jacobian on 1 and 2 threads");
  cmd->add_option("--repeats", a->repeats, "Runs per case")->check(wholeIn(1, 100))
      ->capture_default_str();
  cmd->add_option("--duration", a->duration, "Simulated seconds per run")
      ->check(realIn(0.1, 100.0, "s"))->capture_default_str();
  cmd->add_option("--study", a->study,
                  "Only time a study's candidate evaluator on 1 and 2 threads (evaluations/s)");
  cmd->add_option("--candidates", a->candidates, "Candidates per batch for --study")
      ->check(wholeIn(1, 1000))->capture_default_str();
  cmd->add_option("--scheme", a->scheme,
                  "Integration scheme: the model file's, sampled, rkm, or both in one run")
      ->check(CLI::IsMember({"model", "sampled", "rkm", "both"}))->capture_default_str();
  cmd->add_option("--case", a->only_case, "Only one case: drop, sine or fsm")
      ->check(CLI::IsMember({"drop", "sine", "fsm"}));
  cmd->callback([a, &exit_code] {
    if (!a->study.empty()) {
      benchStudy(*a);
      exit_code = 0;
      return;
    }
    const sim::ModelParams model_params = sim::loadModelParams(resolveDataPath(a->model));
    std::vector<sim::ModelParams> variants;
    auto with = [&](sim::IntegratorScheme s) {
      sim::ModelParams p = model_params;
      p.simulation.integrator = s;
      return p;
    };
    if (a->scheme == "model") variants = {model_params};
    if (a->scheme == "sampled") variants = {with(sim::IntegratorScheme::kSampled)};
    if (a->scheme == "rkm") variants = {with(sim::IntegratorScheme::kRkm)};
    if (a->scheme == "both")
      variants = {with(sim::IntegratorScheme::kSampled), with(sim::IntegratorScheme::kRkm)};
    std::printf("Simbody: %s\nloaded:  %s\nmodel:   %s (friction %s, accuracy %g)\n",
                sim::simbodyBuildDescription().c_str(), sim::simbodyLoadedLibrary().c_str(),
                a->model.c_str(), sim::toString(model_params.contact.friction_model),
                model_params.simulation.accuracy);
    std::printf("%-28s %-8s %10s %12s %16s %10s\n", "case", "scheme", "realtime", "steps/sim-s",
                "dyn-evals/sim-s", "us/eval");
    controller::FsmParams fsm = controller::readFsmParams(resolveDataPath(a->params));
    fsm.xdot_d = 1.0;
    sim::ChannelSchedule hip{sim::ChannelSchedule::Kind::kSine};
    hip.amplitude = 0.004;
    hip.frequency = 2.0;
    sim::ChannelSchedule knee{sim::ChannelSchedule::Kind::kSine};
    knee.amplitude = 0.003;
    knee.frequency = 2.0;
    const bool all = a->only_case.empty();
    for (const sim::ModelParams& params : variants) {
      if (all || a->only_case == "drop") benchCase("passive drop (i = 0)", params, nullptr, *a);
      if (all || a->only_case == "sine")
        benchCase("open-loop sine currents", params,
                  [&] { return std::make_unique<sim::OpenLoopSchedule>(hip, knee); }, *a);
      if (all || a->only_case == "fsm")
        benchCase("closed-loop FSM, 1.0 m/s", params,
                  [&] { return std::make_unique<sim::FsmSource>(fsm); }, *a);
    }
    if (a->jacobian) benchJacobian(variants.front(), fsm);
    exit_code = 0;
  });
}

}  // namespace hoptune::app
