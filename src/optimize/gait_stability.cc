#include "optimize/gait_stability.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "optimize/kenken_return_map.h"
#include "optimize/map_pool.h"
#include "optimize/poincare_plots.h"
#include "sim/atomic_file.h"
#include "sim/controller_state_json.h"

namespace hoptune::optimize {

double GaitStability::spectral_radius() const {
  return ok ? report.floquet.spectral_radius : std::nan("");
}
double GaitStability::residual() const { return ok ? report.fixed_point.residual : std::nan(""); }

GaitStability analyzeGait(const sim::ModelParams& model, controller::FsmParams params,
                          double speed, const GaitStabilityOptions& o) {
  GaitStability out;
  out.desired_speed = speed;
  params.xdot_d = speed;
  try {
    auto map = std::make_shared<const sim::KenkenStrideMap>(model, params, o.accuracy);
    const sim::StrideResult settled = map->converge(o.initial, o.settle);
    if (!settled.ok) {
      out.failure = "the gait did not settle: " + settled.reason;
      return out;
    }
    out.start = settled.next;
    const double phase = settled.next.clock_phase;
    MapPool pool([map, phase] { return std::make_unique<KenkenReturnMap>(map, phase); });
    AnalysisOptions opt;
    opt.fixed_point.max_iterations = o.newton;
    opt.fixed_point.fd_epsilon = o.epsilon;
    // The map is only piecewise smooth (sampled controller): a residual at
    // the level of its noise is a fixed point for practical purposes.
    opt.fixed_point.tolerance = 1e-7;
    opt.require_convergence = false;
    opt.epsilon = o.epsilon;
    opt.step_study_factor = o.step_study ? 10.0 : 0.0;
    opt.check_decay = o.check_decay;
    opt.decay.amplitude = 1e-3;
    opt.decay.floor = 1e-6;
    opt.decay.strides = 8;
    out.report = analyzeLimitCycle(pool, toEigen(settled.next.x), opt);
    out.ok = out.report.floquet.ok;
    if (!out.ok) out.failure = out.report.failure;
  } catch (const std::exception& e) {
    out.ok = false;
    out.failure = std::string("analysis failed: ") + e.what();
  }
  return out;
}

nlohmann::json stabilityJson(const GaitStability& g, const sim::ModelParams& model,
                             const std::string& params_file) {
  nlohmann::json j = g.ok ? toJson(g.report) : nlohmann::json::object();
  j["ok"] = g.ok;
  j["failure"] = g.failure;
  j["desired_speed"] = g.desired_speed;
  j["params_file"] = params_file;
  j["model_hash"] = sim::modelHash(model);
  j["clock_phase"] = g.start.clock_phase;
  j["section"] =
      "the first 0.5 ms controller sample after the flight apex (hip vertical velocity falls "
      "through zero, toe off the ground)";
  return j;
}

namespace {

std::string markdownReport(const GaitStability& r, const GaitStabilityOptions& o,
                           const std::string& params_file, const std::string& model_file) {
  const auto& rep = r.report;
  std::ostringstream md;
  md.precision(4);
  md << "# Stability of the gait at ẋ_d = " << r.desired_speed << " m/s\n\n"
     << "Parameters `" << params_file << "`, model `" << model_file
     << "`. Section: the first 0.5 ms controller sample after the flight apex (ż falls "
        "through 0 with the toe off the ground, localized by Simbody's event handling), so the "
        "clock phase is 0 at every point and a fixed point is a periodic orbit of the sampled "
        "system (src/sim/stride_map.h). Integrator accuracy "
     << o.accuracy << ", finite-difference step ε = " << o.epsilon
     << " of each state's scale. The gait was settled for " << o.settle
     << " apexes first.\n\n";
  if (!r.ok) {
    md << "**Analysis failed:** " << r.failure << "\n";
    return md.str();
  }
  const auto& fl = rep.floquet;
  const auto& fp = rep.fixed_point;
  if (!(fp.residual <= 1e-3)) {
    md << "**No period-one limit cycle.** After " << o.settle << " settling apexes and "
       << fp.iterations << " Newton iterations the section state still moves by " << fp.residual
       << " (scaled ∞-norm) per stride, far above the map's noise: the gait is not periodic "
          "from stride to stride, and the multipliers below are those of the linearization at a "
          "point that is not a fixed point. They do not certify stability.\n\n";
    // Which coordinates still move, in their own units: it tells a gait that
    // wanders from one whose swing timing jitters by a sample.
    const auto n = fp.x.size();
    if (fp.image.size() == n && rep.scales.size() == n && rep.names.size() == static_cast<size_t>(n)) {
      std::vector<int> idx(static_cast<size_t>(fp.x.size()));
      for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
      auto moved = [&](int i) { return std::abs(fp.image[i] - fp.x[i]) / rep.scales[i]; };
      std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return moved(a) > moved(b); });
      md << "Largest changes over one stride at the reported point:\n\n"
         << "| state | x | P(x) | change / scale |\n|---|---|---|---|\n";
      for (size_t k = 0; k < idx.size() && k < 5; ++k) {
        const int i = idx[k];
        md << "| " << rep.names[static_cast<size_t>(i)] << " | " << fp.x[i] << " | " << fp.image[i]
           << " | " << moved(i) << " |\n";
      }
      md << "\n";
    }
  }
  md << "| quantity | value |\n|---|---|\n"
     << "| verdict | **" << toString(fl.verdict) << "** |\n"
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
  md << "\nRerun from the fixed point: `hoptune simulate --controller fsm --params "
     << params_file << " --speed " << r.desired_speed
     << " --initial fixed_point_state.json` (the file holds the plant state, the controller's memory "
        "and the phase of its sample clock, so the run continues the cycle).\n";
  return md.str();
}

}  // namespace

void writeStabilityReport(const GaitStability& g, const sim::ModelParams& model,
                          const controller::FsmParams& params_in,
                          const GaitStabilityOptions& options, const std::string& params_file,
                          const std::string& model_file, const std::string& dir) {
  sim::makeDirectories(dir);
  sim::writeFileAtomic(dir + "/stability.json",
                       stabilityJson(g, model, params_file).dump(2) + "\n");
  sim::writeFileAtomic(dir + "/stability.md", markdownReport(g, options, params_file, model_file));
  if (!g.ok) return;
  char title[96];
  std::snprintf(title, sizeof title, "Floquet multipliers, x_d = %.2f m/s", g.desired_speed);
  writeMultiplierPlot(g.report.floquet, dir, "multipliers", title);
  if (g.report.decay_done) writeDecayPlot(g.report.decay, dir);
  // The fixed point as a state file that `hoptune simulate --initial` reads.
  controller::FsmParams params = params_in;
  params.xdot_d = g.desired_speed;
  sim::KenkenStrideMap map(model, params, options.accuracy);
  sim::KenkenModel km(model);
  sim::SectionPoint p = g.start;
  p.x = fromEigen(g.report.fixed_point.x);
  SimTK::State s;
  controller::FsmState fsm;
  map.unpack(km, p, s, fsm);
  // unpack() puts the last controller sample at t = 0 and the section at
  // t = clock phase; the file keeps both, and the controller's memory.
  const sim::ControllerSnapshot snapshot{fsm, 0.0};
  sim::saveStateJson(km, s, dir + "/fixed_point_state.json", &snapshot);
}

}  // namespace hoptune::optimize
