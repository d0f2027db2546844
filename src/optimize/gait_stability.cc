#include "optimize/gait_stability.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>
#include <sstream>

#include "optimize/kenken_return_map.h"
#include "poincare/map_pool.h"
#include "poincare/poincare_plots.h"
#include "common/atomic_file.h"
#include "common/gnuplot.h"
#include "sim/controller_state_json.h"

namespace hoptune::optimize {

double GaitStability::spectral_radius() const {
  return ok ? report.floquet.spectral_radius : std::nan("");
}
double GaitStability::residual() const { return ok ? report.fixed_point.residual : std::nan(""); }

poincare::RegressionOptions GaitStabilityOptions::kenkenRegressionDefaults() {
  poincare::RegressionOptions r;
  r.states = {"z", "xd", "phi", "phid"};
  r.lead = 1;
  r.strides = 2;
  r.pairs = 24;
  return r;
}

const char* toString(StabilityMethod method) {
  switch (method) {
    case StabilityMethod::kNewton: return "newton";
    case StabilityMethod::kRegression: return "regression";
  }
  return "unknown";
}

std::optional<StabilityMethod> parseStabilityMethod(std::string_view name) {
  if (name == "newton") return StabilityMethod::kNewton;
  if (name == "regression") return StabilityMethod::kRegression;
  return std::nullopt;
}

bool GaitStability::hasCycle(double residual_max) const {
  if (!ok) return false;
  if (method != StabilityMethod::kRegression) return residual() <= residual_max;
  return regression.fit_adequate && regression.fixed_point_inside;
}

std::string GaitStability::noCycleReason(double residual_max) const {
  if (!ok) return failure;
  if (hasCycle(residual_max)) return "";
  if (method != StabilityMethod::kRegression) {
    char b[64];
    std::snprintf(b, sizeof b, "%.4g", residual());
    return std::string("no period-one cycle (residual ") + b + ")";
  }
  if (!regression.fit_adequate) {
    char b[32];
    std::snprintf(b, sizeof b, "%.0f %%", 100 * regression.min_explained);
    return std::string("no verdict (the linear map explains less than ") + b +
           " of a fitted state's variance)";
  }
  return "no period-one cycle (the fitted fixed point lies outside the range of its data)";
}

namespace {

// Largest |a_i − b_i| / scale_i over the indices `fitted`.
double fittedDistance(const ::Eigen::VectorXd& a, const ::Eigen::VectorXd& b,
                      const std::vector<int>& fitted, const ::Eigen::VectorXd& scales) {
  double d = 0;
  for (int i : fitted) d = std::max(d, std::abs(a[i] - b[i]) / scales[i]);
  return d;
}

nlohmann::json namesOf(const std::vector<int>& indices, const std::vector<std::string>& names) {
  nlohmann::json a = nlohmann::json::array();
  for (int i : indices) a.push_back(names[static_cast<size_t>(i)]);
  return a;
}

// The verdict a regression fit supports: none from an inadequate fit, else
// from where its bootstrap interval of the radius lies against 1.
poincare::Verdict regressionVerdict(const poincare::RegressionResult& g) {
  return !g.fit_adequate      ? poincare::Verdict::kMarginal
         : g.radius_upper < 1 ? poincare::Verdict::kStable
         : g.radius_lower > 1 ? poincare::Verdict::kUnstable
                              : poincare::Verdict::kMarginal;
}

// The settled orbit whose mean is the regression's centre: `strides`
// strides from the settled point.
struct AveragedOrbit {
  std::vector<::Eigen::VectorXd> points;  // x_1 … x_K
  std::vector<double> periods;            // their stride periods [s]
  ::Eigen::VectorXd center;               // x̄ = Σ x_k / K
  double spread = 0;                      // max_k ‖D⁻¹(x_k − x̄)‖_∞
  std::string failure;                    // "" or the stride that failed
};

AveragedOrbit averagedOrbit(poincare::MapPool& pool, const ::Eigen::VectorXd& settled, int strides) {
  AveragedOrbit orbit;
  ::Eigen::VectorXd x = settled;
  for (int k = 0; k < strides; ++k) {
    const poincare::MapResult r = pool.apply(x);
    if (!r.ok) {
      orbit.failure = "the settled gait failed on stride " + std::to_string(k + 1) +
                      " of the averaged orbit: " + r.failure;
      return orbit;
    }
    x = r.next;
    orbit.points.push_back(x);
    orbit.periods.push_back(r.period);
  }
  orbit.center = ::Eigen::VectorXd::Zero(settled.size());
  for (const auto& p : orbit.points) orbit.center += p;
  orbit.center /= static_cast<double>(orbit.points.size());
  for (const auto& p : orbit.points)
    orbit.spread = std::max(
        orbit.spread, (p - orbit.center).cwiseQuotient(pool.scales()).cwiseAbs().maxCoeff());
  return orbit;
}

// The least explained variance over the fitted states of a fit (a state
// that does not vary has none and is skipped); NaN for a failed fit.
double leastExplained(const poincare::RegressionResult& t) {
  double least = std::nan("");
  if (t.ok)
    for (int i : t.fitted)
      if (std::isfinite(t.explained[i]) && !(t.explained[i] >= least)) least = t.explained[i];
  return least;
}

// Climbs the amplitude ladder with clouds of `pairs` pairs around `center`:
// the first adequate fit, or the last, becomes out.regression, and every
// rung tried is recorded in out.amplitude_trials and out.ladder_strides.
void runLadder(poincare::MapPool& pool, const ::Eigen::VectorXd& center,
               const std::vector<bool>& held, const std::vector<double>& ladder,
               const poincare::RegressionOptions& regression, int pairs,
               poincare::StrideCache& cache, GaitStability& out) {
  out.amplitude_trials.clear();
  out.ladder_strides = 0;
  for (size_t k = 0; k < ladder.size(); ++k) {
    const double a = ladder[k];
    poincare::RegressionOptions ro = regression;
    ro.amplitude = a;
    std::ostringstream phase;
    phase << "regression cloud";
    if (ladder.size() > 1) phase << " " << k + 1 << "/" << ladder.size();
    phase << " (amplitude " << a << ", " << (pairs > 0 ? std::to_string(pairs) : "auto")
          << " pairs): starts";
    pool.setPhase(phase.str());
    ro.pairs = pairs;
    poincare::RegressionResult t = poincare::regressionJacobian(pool, center, held, ro, &cache);
    out.ladder_strides += t.evaluations;
    out.amplitude_trials.emplace_back(a, leastExplained(t));
    // A rung whose cloud leaves the basin ends the ladder (a larger cloud
    // would too); the fit of the rung before it, if any, stands.
    if (!t.ok && out.amplitude_trials.size() > 1) break;
    out.regression = std::move(t);
    if (!out.regression.ok || out.regression.fit_adequate) break;
  }
}

// The regression's fits around `center`: the amplitude ladder, and, when its
// kept fit is undecided (adequate, with an interval that contains 1) and
// o.pairs_undecided is above the pairs used, the ladder again with that
// many pairs; the first cloud's radius and interval are then kept in `out`.
void fitLadders(poincare::MapPool& pool, const ::Eigen::VectorXd& center,
                const std::vector<bool>& held, const GaitStabilityOptions& o, GaitStability& out) {
  const std::vector<double> ladder =
      o.amplitudes.empty() ? std::vector<double>{o.regression.amplitude} : o.amplitudes;
  checkAmplitudeLadder(ladder, "stability option 'amplitudes'");
  checkSecondCloud(o.regression.pairs, o.pairs_undecided, "stability option 'pairs'",
                   "stability option 'pairs_undecided'");
  // A second cloud starts with the first cloud's pairs (same centre, seed
  // and rungs), which the cache then serves instead of simulating again.
  poincare::StrideCache cache;
  runLadder(pool, center, held, ladder, o.regression, o.regression.pairs, cache, out);
  const poincare::RegressionResult& first = out.regression;
  // Pairs 0 means "twice the fitted coordinates" (RegressionOptions).
  const int used = o.regression.pairs > 0 ? o.regression.pairs
                                          : 2 * static_cast<int>(first.fitted.size());
  const bool undecided = o.pairs_undecided > used && first.ok && first.fit_adequate &&
                         regressionVerdict(first) == poincare::Verdict::kMarginal;
  if (undecided && o.stop_without_cycle && !first.fixed_point_inside) {
    // No cycle inside the first cloud's data: more pairs around the same
    // centre narrow the interval of a map that has no fixed point there.
    out.skipped_without_cycle = true;
    return;
  }
  if (undecided) {
    out.first_pairs = used;
    out.first_radius = first.spectral_radius;
    out.first_lower = first.radius_lower;
    out.first_upper = first.radius_upper;
    runLadder(pool, center, held, ladder, o.regression, o.pairs_undecided, cache, out);
  }
}

// The multipliers and eigenvectors of the fit's block on its fitted states,
// named after them (the other coordinates only add zero multipliers).
poincare::FloquetResult fittedBlockFloquet(const poincare::RegressionResult& g,
                                           const std::vector<std::string>& names,
                                           const ::Eigen::VectorXd& scales) {
  const int m = static_cast<int>(g.fitted.size());
  ::Eigen::MatrixXd block(m, m);
  ::Eigen::VectorXd block_scales(m);
  std::vector<std::string> block_names;
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) block(a, b) = g.scaled(g.fitted[a], g.fitted[b]);
    block_scales[a] = scales[g.fitted[a]];
    block_names.push_back(names[static_cast<size_t>(g.fitted[a])]);
  }
  return poincare::floquetAnalysis(block, block_scales, block_names);
}

// The per-stride multipliers of a fit of Pʰ, whose multipliers are μ = λʰ
// with the eigenvectors of the one-stride map: the h-th roots. A real μ gets
// the real root for odd h (sign kept) and the positive one for even h (the
// sign of λ is lost); a complex pair gets its principal roots (arguments
// only modulo 2π/h). Each multiplier's class is unchanged, since |λ| < 1
// exactly when |λʰ| < 1.
void perStrideMultipliers(int horizon, poincare::FloquetResult& floquet) {
  const double inv_h = 1.0 / horizon;
  for (poincare::Multiplier& mu : floquet.multipliers) {
    const bool real = std::abs(mu.value.imag()) <= 1e-12 * std::abs(mu.value);
    if (real) {
      const double x = mu.value.real();
      const double root = std::pow(std::abs(x), inv_h);
      mu.value = {horizon % 2 == 1 && x < 0 ? -root : root, 0.0};
    } else {
      mu.value = std::pow(mu.value, inv_h);
    }
    mu.modulus = std::abs(mu.value);
  }
  floquet.spectral_radius = std::pow(floquet.spectral_radius, inv_h);
  floquet.spectral_radius_excluding_neutral =
      std::pow(floquet.spectral_radius_excluding_neutral, inv_h);
}

// The regression branch of analyzeGait: average an orbit from the settled
// point, fit the map around its mean, and report the fit's multipliers.
void analyzeByRegression(poincare::MapPool& pool, const ::Eigen::VectorXd& settled,
                         const GaitStabilityOptions& o, GaitStability& out) {
  if (o.orbit < 2 || o.orbit > 200)
    throw std::invalid_argument("stability option 'orbit' = " + std::to_string(o.orbit) +
                                " is out of range; valid: [2, 200]");
  poincare::LimitCycleReport& rep = out.report;
  rep.names = pool.names();
  rep.scales = pool.scales();
  pool.setPhase("averaged orbit");
  const AveragedOrbit orbit = averagedOrbit(pool, settled, o.orbit);
  if (!orbit.failure.empty()) {
    out.failure = orbit.failure;
    return;
  }
  out.orbit_spread = orbit.spread;
  out.orbit_strides = o.orbit;
  const ::Eigen::VectorXd& center = orbit.center;
  fitLadders(pool, center, poincare::constantCoordinates(orbit.points, rep.scales), o, out);
  const poincare::RegressionResult& g = out.regression;
  if (!g.ok) {
    out.failure = g.failure;
    return;
  }
  rep.floquet = fittedBlockFloquet(g, rep.names, rep.scales);
  if (!rep.floquet.ok) {
    out.failure = rep.floquet.failure;
    return;
  }
  if (g.horizon > 1) perStrideMultipliers(g.horizon, rep.floquet);
  rep.floquet.verdict = regressionVerdict(g);
  rep.fixed_point.x = center;
  rep.fixed_point.image = g.image_center;
  rep.fixed_point.residual = fittedDistance(g.image_center, center, g.fitted, rep.scales);
  double period = 0;
  for (double t : orbit.periods) period += t;
  rep.fixed_point.period = period / static_cast<double>(orbit.periods.size());
  rep.fixed_point.message = "regression: no Newton iterations; centre = mean of the orbit";
  rep.threads = pool.lastThreadCount();
  rep.ok = true;
  out.ok = true;
}

}  // namespace

void checkSecondCloud(int pairs, int pairs_undecided, const std::string& first,
                      const std::string& second) {
  if (pairs_undecided < 0 || (pairs_undecided > 0 && pairs > 0 && pairs_undecided <= pairs))
    throw std::invalid_argument(second + " = " + std::to_string(pairs_undecided) + " must be above " +
                                first + " = " + std::to_string(pairs) + " (or 0: off)");
}

void checkAmplitudeLadder(const std::vector<double>& amplitudes, const std::string& what) {
  for (size_t k = 1; k < amplitudes.size(); ++k)
    if (!(amplitudes[k] > amplitudes[k - 1]))
      throw std::invalid_argument(what + ": a ladder must ascend, but entry " +
                                  std::to_string(k + 1) + " (" + std::to_string(amplitudes[k]) +
                                  ") is not above the one before it");
}

GaitStability analyzeOrbitByRegression(poincare::MapPool& pool, const ::Eigen::VectorXd& settled,
                                       const GaitStabilityOptions& options) {
  GaitStability out;
  out.method = StabilityMethod::kRegression;
  analyzeByRegression(pool, settled, options, out);
  return out;
}

poincare::PoolMonitor progressMonitor(common::ProgressLine& line) {
  poincare::PoolMonitor m;
  m.progress = [&line](const std::string& phase, int done, int total) {
    line.update(phase, done, total);
  };
  m.stop = [] { return common::stopRequested(); };
  return m;
}

GaitStability analyzeGait(const sim::ModelParams& model, controller::FsmParams params,
                          double speed, const GaitStabilityOptions& o) {
  GaitStability out;
  out.desired_speed = speed;
  params.xdot_d = speed;
  const std::string settling = "settling (" + std::to_string(o.settle) + " apexes)";
  if (o.monitor.progress) o.monitor.progress(settling, 0, 1);
  try {
    auto map = std::make_shared<const sim::KenkenStrideMap>(model, params, o.accuracy);
    const sim::StrideResult settled = map->converge(o.initial, o.settle);
    if (!settled.ok) {
      out.failure = "the gait did not settle: " + settled.reason;
      return out;
    }
    if (o.monitor.progress) o.monitor.progress(settling, 1, 1);
    out.start = settled.next;
    const double phase = settled.next.clock_phase;
    poincare::MapPool pool([map, phase] { return std::make_unique<KenkenReturnMap>(map, phase); });
    pool.setMonitor(o.monitor);
    out.method = o.method;
    // A requested stop overrides whatever the skipped tasks made fail.
    auto noteStop = [&] {
      if (!pool.stopped()) return;
      out.stopped = true;
      out.stopped_phase = pool.stoppedPhase();
      out.ok = false;
      out.failure = "stopped on request during " + out.stopped_phase + "; this report is partial";
    };
    if (o.method == StabilityMethod::kRegression) {
      analyzeByRegression(pool, toEigen(settled.next.x), o, out);
      noteStop();
      return out;
    }
    poincare::AnalysisOptions opt;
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
    if (o.stop_without_cycle) opt.linearize_below_residual = o.residual_max;
    pool.setPhase("fixed-point search");
    out.report = poincare::analyzeLimitCycle(pool, toEigen(settled.next.x), opt);
    out.ok = out.report.floquet.ok;
    out.skipped_without_cycle = out.report.skipped_without_cycle;
    if (!out.ok) out.failure = out.report.failure;
    noteStop();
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
  // An analysis that ended early keeps what it had done (the keys appear
  // only then, so every other report is as before).
  if (g.stopped) {
    j["stopped"] = true;
    j["stopped_phase"] = g.stopped_phase;
  }
  if (g.skipped_without_cycle) j["skipped_without_cycle"] = true;
  if (!g.ok && (g.stopped || g.skipped_without_cycle) && g.report.fixed_point.image.size() > 0)
    j["partial"] = toJson(g.report);
  j["desired_speed"] = g.desired_speed;
  j["params_file"] = params_file;
  j["model_hash"] = sim::modelHash(model);
  j["clock_phase"] = g.start.clock_phase;
  j["section"] =
      "the first 0.5 ms controller sample after the flight apex (hip vertical velocity falls "
      "through zero, toe off the ground)";
  j["method"] = toString(g.method);
  if (g.ok && g.method == StabilityMethod::kRegression) {
    const poincare::RegressionResult& r = g.regression;
    const auto& names = g.report.names;
    auto named = [&](const ::Eigen::VectorXd& v) { return poincare::namedJson(v, names); };
    std::vector<int> held_indices;
    for (int i = 0; i < static_cast<int>(r.held.size()); ++i)
      if (r.held[static_cast<size_t>(i)]) held_indices.push_back(i);
    const nlohmann::json held = namesOf(held_indices, names);
    const nlohmann::json fitted = namesOf(r.fitted, names);
    j["regression"] = {{"amplitude", r.amplitude},
                       {"states", fitted},
                       {"lead", r.lead},
                       {"strides_per_start", r.strides},
                       {"rows", r.rows},
                       {"design_condition", r.design_condition},
                       {"fit_adequate", r.fit_adequate},
                       {"min_explained", r.min_explained},
                       {"pairs", r.pairs},
                       {"seed", r.seed},
                       {"strides", r.evaluations},
                       {"orbit_strides", g.orbit_strides},
                       {"orbit_spread", g.orbit_spread},
                       {"held", held},
                       {"horizon", r.horizon},
                       {"spectral_radius", r.spectral_radius},
                       {"radius_lower", r.radius_lower},
                       {"radius_upper", r.radius_upper},
                       {"confidence", r.confidence},
                       {"bootstrap", r.bootstrap},
                       {"center", named(r.center)},
                       {"image_center", named(r.image_center)},
                       {"fixed_point", r.fixed_point.size() ? named(r.fixed_point) : nlohmann::json(nullptr)},
                       {"has_cycle", g.hasCycle(0)},
                       {"residual_rms", named(r.residual_rms)},
                       {"explained", named(r.explained)},
                       {"scaled", poincare::matrixJson(r.scaled)}};
    nlohmann::json trials = nlohmann::json::array();
    for (const auto& [a, least] : g.amplitude_trials)
      trials.push_back({{"amplitude", a},
                        {"explained_min", std::isfinite(least) ? nlohmann::json(least)
                                                               : nlohmann::json(nullptr)}});
    j["regression"]["amplitude_trials"] = trials;
    j["regression"]["ladder_strides"] = g.ladder_strides;
    if (g.first_pairs > 0)
      j["regression"]["first_cloud"] = {{"pairs", g.first_pairs},
                                        {"spectral_radius", g.first_radius},
                                        {"radius_lower", g.first_lower},
                                        {"radius_upper", g.first_upper}};
  }
  return j;
}

namespace {

std::string multiplierTable(const poincare::FloquetResult& fl) {
  std::ostringstream md;
  md.precision(4);
  md << "| # | Re | Im | modulus | class | largest components |\n"
     << "|---|---|---|---|---|---|\n";
  for (size_t k = 0; k < fl.multipliers.size() && k < 8; ++k) {
    const auto& m = fl.multipliers[k];
    std::string comps;
    for (const auto& c : m.largest) comps += (comps.empty() ? "" : ", ") + c.name;
    md << "| " << k + 1 << " | " << m.value.real() << " | " << m.value.imag() << " | "
       << m.modulus << " | " << m.label << " | " << comps << " |\n";
  }
  return md.str();
}

std::string rerunLine(const GaitStability& r, const std::string& params_file) {
  std::ostringstream md;
  md << "\nRerun from the analysed point: `hoptune simulate --controller fsm --params "
     << params_file << " --speed " << r.desired_speed
     << " --initial fixed_point_state.json` (the file holds the plant state, the controller's memory "
        "and the phase of its sample clock, so the run continues the cycle).\n";
  return md.str();
}

std::string fmtPercent(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f %%", 100 * f);
  return b;
}

// The regression report's first paragraph, up to the bootstrap: what was
// fitted, to which cloud, and whether the map is reduced.
std::string regressionCloudText(const GaitStability& r) {
  const poincare::RegressionResult& g = r.regression;
  const auto& rep = r.report;
  std::ostringstream md;
  md.precision(4);
  int held = 0;
  for (bool h : g.held) held += h;
  std::string fitted;
  for (int i : g.fitted) fitted += (fitted.empty() ? "" : ", ") + rep.names[static_cast<size_t>(i)];
  const bool reduced = static_cast<int>(g.fitted.size()) + held < static_cast<int>(g.held.size());
  md << "Method: **regression** (src/optimize/regression_jacobian.h). The sampled controller "
        "dates lift-off, touchdown and the end of thrust to its 0.5 ms sample, so the stride map "
        "jumps by a sample's worth of motion across thin bands of state space and Newton cannot "
        "certify a fixed point. Instead a linear map z' ≈ c + S (z − z̄) is fitted by least "
        "squares to stride-to-stride data, in units of each state's scale. "
     << 2 * g.pairs << " starts (" << g.pairs
     << " antithetic pairs, uniform in the hypercube, seed " << g.seed << ") at z̄ ± " << g.amplitude
     << " in the states **" << fitted << "**, around the mean z̄ of " << r.orbit_strides
     << " strides of the settled orbit";
  if (g.lead > 0)
    md << "; each start runs " << g.lead << " stride" << (g.lead > 1 ? "s" : "")
       << " first, and the fit uses the " << g.strides << " stride pair" << (g.strides > 1 ? "s" : "")
       << " after that (" << g.rows << " pairs in all)";
  md << ".";
  if (g.horizon > 1)
    md << " Each pair spans **" << g.horizon << " strides**: the fit is of the " << g.horizon
       << "-stride map, whose multipliers are the " << g.horizon
       << "th powers of the stride map's (a contracting perturbation has shrunk to ρʰ of the "
          "amplitude, so the verdict is taken farther from 1). The radius, "
          "its interval and the multipliers below are per stride: the "
       << g.horizon << "th roots of the fitted map's (arguments only modulo 2π/" << g.horizon
       << ").";
  if (reduced)
    md << " This is a **reduced map** on those states: the others (the leg's joints during the "
          "swing, the hydraulics, the controller's estimates and stride memory) are taken as "
          "slaved to them within a stride, which the lead stride lets the dynamics enforce; "
          "their multipliers are not estimated. The multipliers below are those of the reduced "
          "map.";
  else if (held > 0)
    md << " " << held << " coordinates that the section fixes are not perturbed; they add zero "
          "multipliers.";
  return md.str();
}

// The rest of the regression report's first paragraph: the bootstrap, the
// amplitude ladder (when it had several rungs) and a second cloud.
std::string regressionLadderText(const GaitStability& r) {
  const poincare::RegressionResult& g = r.regression;
  std::ostringstream md;
  md.precision(4);
  md << " The radius interval is a bootstrap over the pairs (" << g.bootstrap
     << " resamples).";
  if (r.amplitude_trials.size() > 1) {
    md << " Amplitude ladder (the first whose fit explains at least " << fmtPercent(g.min_explained)
       << " of every fitted state's variance is kept):";
    for (size_t k = 0; k < r.amplitude_trials.size(); ++k)
      md << (k ? "," : "") << " " << r.amplitude_trials[k].first << " ("
         << (std::isfinite(r.amplitude_trials[k].second)
                 ? fmtPercent(r.amplitude_trials[k].second) + " at least"
                 : std::string("failed"))
         << (r.amplitude_trials[k].first == g.amplitude ? ", used)" : ")");
    md << ".";
  }
  if (r.first_pairs > 0)
    md << " A first cloud of " << r.first_pairs << " pairs left the verdict undecided (radius "
       << r.first_radius << ", interval [" << r.first_lower << ", " << r.first_upper
       << "] contains 1), so the ladder was run again with the larger cloud above; every value "
          "below is the larger cloud's.";
  return md.str();
}

// Why the regression report's verdict is what it is, for its table.
std::string regressionVerdictReason(const poincare::RegressionResult& g, poincare::Verdict verdict) {
  if (!g.fit_adequate)
    return "undecided: the linear map explains less than " + fmtPercent(g.min_explained) +
           " of some fitted state's variance, so the map is dominated by its jumps at this "
           "amplitude";
  return verdict == poincare::Verdict::kStable     ? "the interval lies below 1"
         : verdict == poincare::Verdict::kUnstable ? "the interval lies above 1"
                                                   : "the interval contains 1";
}

// What the fitted fixed point's position says about a cycle, for the
// regression report's table.
std::string regressionFixedPointNote(const GaitStability& r) {
  const int h = r.regression.horizon;
  if (!r.hasCycle(0))
    return " (outside the range of the fitted data: no period-one cycle where the fit holds)";
  if (h > 1)
    return " (inside the range of the fitted data: a fixed point of the averaged " +
           std::to_string(h) + "-stride map, a cycle of period one or a divisor of " +
           std::to_string(h) + ")";
  return " (inside the range of the fitted data: a period-one cycle of the averaged map)";
}

// The regression report's table of results.
std::string regressionTable(const GaitStability& r) {
  const poincare::RegressionResult& g = r.regression;
  const auto& rep = r.report;
  std::ostringstream md;
  md.precision(4);
  md << "| quantity | value |\n|---|---|\n"
     << "| verdict | **" << toString(rep.floquet.verdict) << "** ("
     << regressionVerdictReason(g, rep.floquet.verdict) << ") |\n"
     << (g.horizon > 1 ? "| spectral radius per stride (the " + std::to_string(g.horizon) +
                             "th root of the fit's) | "
                       : std::string("| spectral radius of the fit | "))
     << g.spectral_radius << " |\n"
     << "| " << 100 * g.confidence << " % bootstrap interval | [" << g.radius_lower << ", "
     << g.radius_upper << "] |\n"
     << "| mean stride period over the orbit | " << rep.fixed_point.period << " s |\n"
     << "| orbit spread (largest scaled distance of a stride from the mean, every state) | "
     << r.orbit_spread << " |\n"
     << "| fitted " << (g.horizon > 1 ? std::to_string(g.horizon) + "-stride" : std::string("one-stride"))
     << " change at the centre, c − z̄ (scaled ∞-norm, fitted states) | "
     << rep.fixed_point.residual << " |\n";
  if (g.fixed_point.size() == g.center.size())
    md << "| fitted fixed point's distance from the centre (scaled ∞-norm, fitted states) | "
       << fittedDistance(g.fixed_point, g.center, g.fitted, rep.scales)
       << regressionFixedPointNote(r) << " |\n";
  md << "| condition number of the fitted inputs | " << g.design_condition << " |\n"
     << "| strides simulated | " << g.evaluations
     << (r.amplitude_trials.size() > 1
             ? " in the kept fit; " + std::to_string(r.ladder_strides) + " over the ladder's " +
                   std::to_string(r.amplitude_trials.size()) + " rungs"
             : std::string())
     << " |\n";
  return md.str();
}

// How well the fit predicts each fitted state, and the four worst of the
// states neither fitted nor held.
std::string explainedTable(const GaitStability& r) {
  const poincare::RegressionResult& g = r.regression;
  std::ostringstream md;
  md.precision(4);
  md << "\n## What the linear map explains\n\nRMS of the fit's residual per state, in units of "
        "its scale (the sampled controller's jumps and the map's curvature at this amplitude), "
        "and the fraction of the state's variance over the data that the fit explains:\n\n"
        "| state | fitted | residual RMS / scale | explained variance |\n|---|---|---|---|\n";
  std::vector<int> rest;
  for (int i = 0; i < g.residual_rms.size(); ++i)
    if (std::find(g.fitted.begin(), g.fitted.end(), i) == g.fitted.end() &&
        !g.held[static_cast<size_t>(i)])
      rest.push_back(i);
  std::stable_sort(rest.begin(), rest.end(),
                   [&](int a, int b) { return g.residual_rms[a] > g.residual_rms[b]; });
  auto line = [&](int i, bool fit) {
    md << "| " << r.report.names[static_cast<size_t>(i)] << " | " << (fit ? "yes" : "no") << " | "
       << g.residual_rms[i] << " | " << g.explained[i] << " |\n";
  };
  for (int i : g.fitted) line(i, true);
  for (size_t k = 0; k < rest.size() && k < 4; ++k) line(rest[k], false);
  return md.str();
}

// Which coordinates still move over one stride at the fixed-point search's
// last point, in their own units: it tells a gait that wanders from one
// whose swing timing jitters by a sample. Empty without that point.
std::string movingStatesTable(const poincare::LimitCycleReport& rep) {
  const poincare::FixedPointResult& fp = rep.fixed_point;
  const auto n = fp.x.size();
  if (n == 0 || fp.image.size() != n || rep.scales.size() != n ||
      rep.names.size() != static_cast<size_t>(n))
    return "";
  std::ostringstream md;
  md.precision(4);
  std::vector<int> idx(static_cast<size_t>(n));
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
  return md.str() + "\n";
}

// The report of an analysis that a stop request or stop_without_cycle
// ended early: what it found before it ended.
std::string endedEarlyMarkdown(const GaitStability& r, const GaitStabilityOptions& o) {
  std::ostringstream md;
  md.precision(4);
  const poincare::FixedPointResult& fp = r.report.fixed_point;
  if (r.stopped) {
    md << "**Stopped on request** during " << r.stopped_phase
       << ": this report is partial, and it certifies nothing. Done before the stop: the gait "
          "settled for "
       << o.settle << " apexes";
    if (fp.image.size() > 0)
      md << ", and the fixed-point search reached scaled residual " << fp.residual << " after "
         << fp.iterations << " Newton iterations";
    md << ". Run the command again for the whole analysis.\n\n";
  } else {
    md << "**No period-one limit cycle.** " << r.failure
       << " (stability.stop_without_cycle): they would describe a point that is on no orbit. "
          "There is no verdict.\n\n";
  }
  md << movingStatesTable(r.report);
  return md.str();
}

std::string regressionMarkdown(const GaitStability& r, const std::string& params_file) {
  return regressionCloudText(r) + regressionLadderText(r) + "\n\n" + regressionTable(r) +
         explainedTable(r) + "\n## Multipliers\n\n" + multiplierTable(r.report.floquet) +
         "\n![multipliers](multipliers.png)\n" + rerunLine(r, params_file);
}

}  // namespace

std::string stabilityMarkdown(const GaitStability& r, const GaitStabilityOptions& o,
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
  if (!r.ok && (r.stopped || r.skipped_without_cycle))
    return md.str() + endedEarlyMarkdown(r, o) + rerunLine(r, params_file);
  if (!r.ok) {
    md << "**Analysis failed:** " << r.failure << "\n";
    return md.str();
  }
  if (r.method == StabilityMethod::kRegression && r.skipped_without_cycle)
    md << "**No period-one cycle in the first cloud:** the fitted map's fixed point lies "
          "outside the range of its data, so the second, larger cloud was skipped "
          "(stability.stop_without_cycle).\n\n";
  if (r.method == StabilityMethod::kRegression) return md.str() + regressionMarkdown(r, params_file);
  const auto& fl = rep.floquet;
  const auto& fp = rep.fixed_point;
  if (!(fp.residual <= 1e-3)) {
    md << "**No period-one limit cycle.** After " << o.settle << " settling apexes and "
       << fp.iterations << " Newton iterations the section state still moves by " << fp.residual
       << " (scaled ∞-norm) per stride, far above the map's noise: the gait is not periodic "
          "from stride to stride, and the multipliers below are those of the linearization at a "
          "point that is not a fixed point. They do not certify stability.\n\n";
    md << movingStatesTable(rep);
  }
  // Without a fixed point there is nothing to certify: no verdict, and no
  // decay check (its "measured" rate would be the drift of a point that is
  // not on the orbit).
  const bool cycle = r.hasCycle(1e-3);
  md << "| quantity | value |\n|---|---|\n";
  if (cycle)
    md << "| verdict | **" << toString(fl.verdict) << "** |\n"
       << "| spectral radius | " << fl.spectral_radius << " |\n";
  else
    md << "| verdict | none: no fixed point was found |\n"
       << "| spectral radius of the linearization at the last point (not a stability measure) | "
       << fl.spectral_radius << " |\n";
  md << "| stride period | " << rep.fixed_point.period << " s |\n"
     << "| fixed-point residual (scaled ∞-norm) | " << rep.fixed_point.residual << " after "
     << rep.fixed_point.iterations << " Newton iterations"
     << (rep.fixed_point.converged ? "" : " (not below the 1e-7 target)") << " |\n";
  if (rep.step_study_done)
    md << "| step-size study, ε vs 10ε: matrix / multipliers / spectral radius | "
       << rep.step_study.matrix_disagreement << " / " << rep.step_study.multiplier_disagreement
       << " / " << rep.step_study.spectral_radius_disagreement << " |\n";
  if (rep.decay_done && cycle)
    md << "| decay along the dominant eigenvector: predicted / measured per stride | "
       << rep.decay.predicted << " / " << rep.decay.measured << " |\n";
  md << "\n## Largest multipliers" << (cycle ? "" : " of the linearization at the last point")
     << "\n\n" << multiplierTable(fl) << "\n![multipliers](multipliers.png)\n\n";
  if (rep.decay_done && cycle) md << "![decay](decay.png)\n\n![return map](return_map.png)\n";
  md << rerunLine(r, params_file);
  return md.str();
}

void writeStabilityReport(const GaitStability& g, const sim::ModelParams& model,
                          const controller::FsmParams& params_in,
                          const GaitStabilityOptions& options, const std::string& params_file,
                          const std::string& model_file, const std::string& dir,
                          const nlohmann::json& extra) {
  common::makeDirectories(dir);
  nlohmann::json j = stabilityJson(g, model, params_file);
  if (extra.is_object()) j.update(extra);
  common::writeFileAtomic(dir + "/stability.json", j.dump(2) + "\n");
  common::writeFileAtomic(dir + "/stability.md", stabilityMarkdown(g, options, params_file, model_file));
  if (!g.ok) return;
  char title[96];
  std::snprintf(title, sizeof title, "Floquet multipliers, x_d = %.2f m/s", g.desired_speed);
  poincare::writeMultiplierPlot(g.report.floquet, dir, "multipliers", title);
  // A decay plot only where there is an orbit to decay to (stabilityMarkdown).
  const bool cycle = g.method == StabilityMethod::kRegression || g.hasCycle(1e-3);
  common::removeFigure(dir, "decay");
  common::removeFigure(dir, "return_map");
  if (g.report.decay_done && cycle) {
    poincare::writeDecayPlot(g.report.decay, dir);
    // The return map of the body's apex state that the decay moves most.
    static const std::vector<std::pair<std::string, std::string>> kBody = {
        {"xd", "m/s"}, {"z", "m"}, {"phi", "rad"}, {"phid", "rad/s"}, {"zd", "m/s"}};
    std::vector<std::string> among;
    for (const auto& b : kBody) among.push_back(b.first);
    const int i = poincare::returnMapCoordinate(g.report.decay, g.report.scales, g.report.names, among);
    std::string unit;
    for (const auto& b : kBody)
      if (b.first == g.report.names[static_cast<std::size_t>(i)]) unit = b.second;
    char map_title[64];
    std::snprintf(map_title, sizeof map_title, "Return map, x_d = %.2f m/s", g.desired_speed);
    poincare::writeReturnMapPlot(g.report.decay, g.report.fixed_point.x, i,
                                 g.report.names[static_cast<std::size_t>(i)], unit, dir,
                                 "return_map", map_title);
  }
  // The fixed point as a state file that `hoptune simulate --initial` reads:
  // Newton's point, or the regression's centre (the mean of the settled orbit).
  controller::FsmParams params = params_in;
  params.xdot_d = g.desired_speed;
  saveSectionState(model, params, options.accuracy, g.start, g.report.fixed_point.x,
                   dir + "/fixed_point_state.json");
}

void saveSectionState(const sim::ModelParams& model, const controller::FsmParams& params,
                      double accuracy, sim::SectionPoint p, const ::Eigen::VectorXd& x,
                      const std::string& path) {
  const sim::KenkenStrideMap map(model, params, accuracy);
  sim::KenkenModel km(model);
  p.x = fromEigen(x);
  SimTK::State s;
  controller::FsmState fsm;
  map.unpack(km, p, s, fsm);
  // unpack() puts the last controller sample at t = 0 and the section at
  // t = clock phase; the file keeps both, and the controller's memory.
  const sim::ControllerSnapshot snapshot{fsm, 0.0};
  sim::saveStateJson(km, s, path, &snapshot);
}

}  // namespace hoptune::optimize
