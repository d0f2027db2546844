// `hoptune poincare`: limit-cycle and Floquet analysis of a gait on the
// flight-apex Poincaré section.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include <omp.h>

#include "controller/fsm_params.h"
#include "hoptune/commands.h"
#include "optimize/kenken_return_map.h"
#include "optimize/map_pool.h"
#include "optimize/poincare.h"
#include "optimize/poincare_plots.h"
#include "sim/atomic_file.h"
#include "sim/run_output.h"
#include "sim/stride_map.h"

namespace hoptune::app {
namespace {

struct PoincareArgs {
  std::string model = kDefaultModel;
  std::string params = "studies/fsm_baseline.yaml";
  double speed = std::numeric_limits<double>::quiet_NaN();
  std::string out = "out/poincare";
  int settle = 12;
  double accuracy = 1e-9;
  double epsilon = 1e-5;
  int newton = 3;
  std::string sweep;
};

struct Analysis {
  bool ok = false;
  std::string failure;
  sim::SectionPoint start;
  optimize::LimitCycleReport report;
};

Analysis analyze(const sim::ModelParams& model, controller::FsmParams params, double speed,
                 const PoincareArgs& a, bool decay) {
  Analysis out;
  params.xdot_d = speed;
  auto map = std::make_shared<const sim::KenkenStrideMap>(model, params, a.accuracy);
  std::fprintf(stderr, "poincare: x_d = %.2f m/s: converging by simulation (%d apexes)\n", speed,
               a.settle);
  const sim::StrideResult settled = map->converge(sim::InitialCondition{}, a.settle);
  if (!settled.ok) {
    out.failure = "the gait did not settle: " + settled.reason;
    return out;
  }
  out.start = settled.next;
  const double phase = settled.next.clock_phase;
  optimize::MapPool pool([map, phase] {
    return std::make_unique<optimize::KenkenReturnMap>(map, phase);
  });
  optimize::AnalysisOptions opt;
  opt.fixed_point.max_iterations = a.newton;
  opt.fixed_point.fd_epsilon = a.epsilon;
  // The map is only piecewise smooth (sampled controller): a residual at the
  // level of its noise is a fixed point for practical purposes.
  opt.fixed_point.tolerance = 1e-7;
  opt.require_convergence = false;
  opt.epsilon = a.epsilon;
  opt.check_decay = decay;
  opt.decay.amplitude = 1e-3;
  opt.decay.floor = 1e-6;
  opt.decay.strides = 8;
  std::fprintf(stderr, "poincare: Newton refinement and Jacobians (%d states, %d threads)\n",
               pool.dimension(), omp_get_max_threads());
  out.report = optimize::analyzeLimitCycle(pool, optimize::toEigen(settled.next.x), opt);
  out.ok = out.report.floquet.ok;
  if (!out.ok) out.failure = out.report.failure;
  return out;
}

std::string markdownReport(const Analysis& r, double speed, const PoincareArgs& a) {
  const auto& rep = r.report;
  std::ostringstream md;
  md.precision(4);
  md << "# Stability of the gait at ẋ_d = " << speed << " m/s\n\n"
     << "Parameters `" << a.params << "`, model `" << a.model << "`. Section: flight apex (ż falls "
     << "through 0 with the toe off the ground), localized by Simbody's event handling. Integrator "
     << "accuracy " << a.accuracy << ", finite-difference step ε = " << a.epsilon
     << " of each state's scale. Clock phase at the section (time since the last 0.5 ms sample): "
     << r.start.clock_phase * 1e6 << " µs, held for every application of the map.\n\n";
  if (!r.ok) {
    md << "**Analysis failed:** " << r.failure << "\n";
    return md.str();
  }
  const auto& fl = rep.floquet;
  md << "| quantity | value |\n|---|---|\n"
     << "| verdict | **" << optimize::toString(fl.verdict) << "** |\n"
     << "| spectral radius | " << fl.spectral_radius << " |\n"
     << "| stride period | " << rep.fixed_point.period << " s |\n"
     << "| fixed-point residual (scaled ∞-norm) | " << rep.fixed_point.residual << " after "
     << rep.fixed_point.iterations << " Newton iterations"
     << (rep.fixed_point.converged ? "" : " (not below the 1e-7 target)") << " |\n";
  if (rep.step_study_done)
    md << "| step-size study, ε vs 10ε: matrix / multipliers / spectral radius | "
       << rep.step_study.matrix_disagreement << " / " << rep.step_study.multiplier_disagreement
       << " / " << rep.step_study.spectral_radius_disagreement << " |\n";
  if (rep.decay_done)
    md << "| decay along the dominant eigenvector: predicted / measured per stride | "
       << rep.decay.predicted << " / " << rep.decay.measured << " |\n";
  md << "\n## Largest multipliers\n\n| # | Re | Im | modulus | class | largest components |\n"
     << "|---|---|---|---|---|---|\n";
  for (size_t k = 0; k < fl.multipliers.size() && k < 8; ++k) {
    const auto& m = fl.multipliers[k];
    std::string comps;
    for (const auto& c : m.largest) comps += (comps.empty() ? "" : ", ") + c.name;
    md << "| " << k + 1 << " | " << m.value.real() << " | " << m.value.imag() << " | "
       << m.modulus << " | " << m.label << " | " << comps << " |\n";
  }
  md << "\n![multipliers](multipliers.png)\n\n";
  if (rep.decay_done) md << "![decay](decay.png)\n";
  return md.str();
}

int runPoincare(const PoincareArgs& a) {
  const sim::ModelParams model = sim::loadModelParams(resolveDataPath(a.model));
  const controller::FsmParams params = controller::readFsmParams(resolveDataPath(a.params));
  sim::makeDirectories(a.out);
  if (!a.sweep.empty()) {
    double lo, hi, step;
    char c1, c2;
    std::istringstream in(a.sweep);
    if (!(in >> lo >> c1 >> hi >> c2 >> step) || c1 != ':' || c2 != ':' || step <= 0 || hi < lo)
      throw std::runtime_error("--sweep '" + a.sweep + "' must be LO:HI:STEP with STEP > 0");
    std::ostringstream table, dat;
    table << "| ẋ_d [m/s] | spectral radius | verdict | period [s] | note |\n|---|---|---|---|---|\n";
    nlohmann::json rows = nlohmann::json::array();
    for (double v = lo; v <= hi + 1e-9; v += step) {
      const Analysis r = analyze(model, params, v, a, false);
      const double rho = r.ok ? r.report.floquet.spectral_radius : NAN;
      table << "| " << v << " | " << (r.ok ? std::to_string(rho) : "–") << " | "
            << (r.ok ? optimize::toString(r.report.floquet.verdict) : "–") << " | "
            << (r.ok ? std::to_string(r.report.fixed_point.period) : "–") << " | "
            << (r.ok ? "" : r.failure) << " |\n";
      if (r.ok) dat << v << " " << rho << "\n";
      rows.push_back({{"speed", v}, {"ok", r.ok}, {"failure", r.failure},
                      {"spectral_radius", r.ok ? nlohmann::json(rho) : nlohmann::json(nullptr)}});
    }
    sim::writeFileAtomic(a.out + "/sweep.md", table.str());
    sim::writeFileAtomic(a.out + "/sweep.json", rows.dump(2) + "\n");
    sim::writeFileAtomic(a.out + "/sweep.dat", dat.str());
    std::string err;
    const std::string gp = "set terminal pngcairo size 700,450 font 'Sans,10'\nset output '" +
                           a.out + "/sweep.png'\nset grid\nset xlabel 'desired speed [m/s]'\n"
                           "set ylabel 'spectral radius'\nset arrow from graph 0, first 1 to "
                           "graph 1, first 1 nohead dt 2\nplot '" + a.out +
                           "/sweep.dat' w lp pt 7 lw 2 t 'spectral radius'\n";
    if (!sim::runGnuplot(gp, a.out + "/sweep.gp", &err)) std::cerr << "poincare: " << err << "\n";
    std::printf("%s", table.str().c_str());
    return 0;
  }
  const double speed = std::isnan(a.speed) ? params.xdot_d : a.speed;
  const Analysis r = analyze(model, params, speed, a, true);
  nlohmann::json j = r.ok ? optimize::toJson(r.report) : nlohmann::json::object();
  j["ok"] = r.ok;
  j["failure"] = r.failure;
  j["desired_speed"] = speed;
  j["params_file"] = a.params;
  j["model_hash"] = sim::modelHash(model);
  j["clock_phase"] = r.start.clock_phase;
  j["section"] = "flight apex: hip vertical velocity falls through zero, toe off the ground";
  sim::writeFileAtomic(a.out + "/stability.json", j.dump(2) + "\n");
  sim::writeFileAtomic(a.out + "/stability.md", markdownReport(r, speed, a));
  if (r.ok) {
    optimize::writeMultiplierPlot(r.report.floquet, a.out, "multipliers",
                                  "Floquet multipliers, x_d = " + std::to_string(speed));
    if (r.report.decay_done) optimize::writeDecayPlot(r.report.decay, a.out);
    // The fixed point as a state file that `hoptune simulate --initial` reads.
    sim::KenkenStrideMap map(model, params, a.accuracy);
    sim::KenkenModel km(model);
    sim::SectionPoint p = r.start;
    p.x = optimize::fromEigen(r.report.fixed_point.x);
    SimTK::State s;
    controller::FsmState fsm;
    map.unpack(km, p, s, fsm);
    sim::saveStateJson(km, s, a.out + "/fixed_point_state.json");
    std::printf("poincare: %s, spectral radius %.4f, period %.4f s\n",
                optimize::toString(r.report.floquet.verdict), r.report.floquet.spectral_radius,
                r.report.fixed_point.period);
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
      ->check(CLI::Range(-3.0, 5.0));
  cmd->add_option("--out", a->out, "Output directory")->capture_default_str();
  cmd->add_option("--settle", a->settle, "Apexes simulated before the analysis")
      ->check(CLI::Range(1, 200))->capture_default_str();
  cmd->add_option("--accuracy", a->accuracy, "Integrator accuracy of the map")
      ->check(CLI::Range(1e-12, 1e-3))->capture_default_str();
  cmd->add_option("--epsilon", a->epsilon, "Relative finite-difference step")
      ->check(CLI::Range(1e-9, 1e-2))->capture_default_str();
  cmd->add_option("--newton", a->newton, "Newton iterations on P(x) - x")
      ->check(CLI::Range(0, 50))->capture_default_str();
  cmd->add_option("--sweep", a->sweep, "LO:HI:STEP: spectral radius against desired speed");
  cmd->callback([a, &exit_code] { exit_code = runPoincare(*a); });
}

}  // namespace hoptune::app
