#include "poincare/poincare.h"
#include "common/json_number.h"

#include <cmath>
#include <sstream>
#include <utility>

namespace hoptune::poincare {

namespace {

using nlohmann::json;


json complexJson(const std::complex<double>& z) {
  return {{"re", common::jsonNumber(z.real())}, {"im", common::jsonNumber(z.imag())}};
}

json vectorJson(const ::Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(common::jsonNumber(v[i]));
  return a;
}

json doublesJson(const std::vector<double>& v) {
  json a = json::array();
  for (double d : v) a.push_back(common::jsonNumber(d));
  return a;
}

json multiplierJson(const Multiplier& m, const std::vector<std::string>& names) {
  json vec = json::object();
  json vec_units = json::object();
  for (int i = 0; i < m.vector_scaled.size(); ++i) {
    vec[names[static_cast<std::size_t>(i)]] = complexJson(m.vector_scaled[i]);
    vec_units[names[static_cast<std::size_t>(i)]] = complexJson(m.vector[i]);
  }
  json largest = json::array();
  for (const auto& c : m.largest)
    largest.push_back({{"name", c.name}, {"re", common::jsonNumber(c.value.real())},
                       {"im", common::jsonNumber(c.value.imag())}, {"abs", common::jsonNumber(std::abs(c.value))}});
  return {{"re", common::jsonNumber(m.value.real())},
          {"im", common::jsonNumber(m.value.imag())},
          {"modulus", common::jsonNumber(m.modulus)},
          {"class", m.label},
          {"eigenvector_scaled", vec},
          {"eigenvector", vec_units},
          {"largest_components", largest}};
}

}  // namespace

json namedJson(const ::Eigen::VectorXd& v, const std::vector<std::string>& names) {
  json o = json::object();
  for (int i = 0; i < v.size() && i < static_cast<int>(names.size()); ++i)
    o[names[static_cast<std::size_t>(i)]] = common::jsonNumber(v[i]);
  return o;
}

json matrixJson(const ::Eigen::MatrixXd& m) {
  json rows = json::array();
  for (int i = 0; i < m.rows(); ++i) rows.push_back(vectorJson(m.row(i).transpose()));
  return rows;
}


LimitCycleReport analyzeLimitCycle(MapPool& pool, const ::Eigen::VectorXd& guess,
                                   const AnalysisOptions& options) {
  LimitCycleReport report;
  report.names = pool.names();
  report.scales = pool.scales();
  report.fixed_point = findFixedPoint(pool, guess, options.fixed_point);
  const FixedPointResult& fp = report.fixed_point;
  if (fp.image.size() == 0 || (options.require_convergence && !fp.converged)) {
    report.failure = "fixed point: " + fp.message;
    return report;
  }
  if (fp.residual > options.linearize_below_residual) {
    std::ostringstream why;
    why << "no period-one cycle: the fixed-point search ended at scaled residual " << fp.residual
        << " (above " << options.linearize_below_residual << ") after " << fp.iterations
        << " Newton iterations; the Jacobians, multipliers and decay check were skipped";
    report.failure = why.str();
    report.skipped_without_cycle = true;
    return report;
  }
  const bool study = options.step_study_factor > 0 && options.step_study_factor != 1;
  std::vector<double> eps{options.epsilon};
  if (study) eps.push_back(options.step_study_factor * options.epsilon);
  pool.setPhase(study ? "Jacobian columns at eps and 10 eps" : "Jacobian columns");
  std::vector<JacobianResult> jac = finiteDifferenceJacobians(pool, fp.x, eps);
  report.threads = pool.lastThreadCount();
  report.jacobian = jac.front();
  if (study) {
    report.step_study = compareJacobians(std::move(jac[0]), std::move(jac[1]));
    report.step_study_done = true;
  }
  if (!report.jacobian.ok) {
    report.failure = "Jacobian: " + report.jacobian.failure;
    return report;
  }
  report.floquet =
      floquetAnalysis(report.jacobian.scaled, pool.scales(), pool.names(), options.floquet);
  if (!report.floquet.ok) {
    report.failure = report.floquet.failure;
    return report;
  }
  report.ok = true;
  if (options.check_decay) {
    pool.setPhase("decay check");
    report.decay = checkDecay(pool, fp.x, report.floquet, options.decay);
    report.decay_done = true;
  }
  return report;
}

json toJson(const LimitCycleReport& r) {
  json j;
  json states = json::array();
  for (std::size_t i = 0; i < r.names.size(); ++i)
    states.push_back({{"name", r.names[i]},
                      {"scale", common::jsonNumber(i < static_cast<std::size_t>(r.scales.size())
                                           ? r.scales[static_cast<int>(i)]
                                           : NAN)}});
  j["states"] = states;
  j["ok"] = r.ok;
  j["failure"] = r.failure;
  j["threads"] = r.threads;

  const FixedPointResult& fp = r.fixed_point;
  j["fixed_point"] = {{"converged", fp.converged},
                      {"message", fp.message},
                      {"x", namedJson(fp.x, r.names)},
                      {"image", namedJson(fp.image, r.names)},
                      {"residual", common::jsonNumber(fp.residual)},
                      {"residual_history", doublesJson(fp.residual_history)},
                      {"pre_iterations", fp.pre_iterations},
                      {"newton_iterations", fp.iterations},
                      {"map_evaluations", fp.evaluations},
                      {"held", fp.held}};
  j["period"] = common::jsonNumber(fp.period);
  j["residual"] = common::jsonNumber(fp.residual);

  if (r.jacobian.ok) {
    j["jacobian"] = {{"epsilon", common::jsonNumber(r.jacobian.epsilon)},
                     {"steps", namedJson(r.jacobian.steps, r.names)},
                     {"matrix", matrixJson(r.jacobian.jacobian)},
                     {"scaled", matrixJson(r.jacobian.scaled)},
                     {"period_gradient", namedJson(r.jacobian.period_gradient.transpose(), r.names)}};
  }
  if (r.floquet.ok) {
    const FloquetResult& f = r.floquet;
    json mult = json::array();
    for (const auto& m : f.multipliers) mult.push_back(multiplierJson(m, r.names));
    j["multipliers"] = mult;
    j["spectral_radius"] = common::jsonNumber(f.spectral_radius);
    j["spectral_radius_excluding_neutral"] = common::jsonNumber(f.spectral_radius_excluding_neutral);
    j["verdict"] = toString(f.verdict);
    j["neutral_expected"] = f.neutral_expected;
    j["neutral_found"] = f.neutral_found;
    j["modal_condition"] = common::jsonNumber(f.modal_condition);
    j["warnings"] = f.warnings;
    j["dominant"] = f.dominant >= 0
                        ? multiplierJson(f.multipliers[static_cast<std::size_t>(f.dominant)], r.names)
                        : json(nullptr);
  }
  if (r.step_study_done) {
    const StepSizeStudy& s = r.step_study;
    json large = json::array();
    for (const auto& z : s.large_multipliers) large.push_back(complexJson(z));
    j["step_size_study"] = {{"ok", s.ok},
                            {"failure", s.failure},
                            {"epsilon_small", common::jsonNumber(s.small.epsilon)},
                            {"epsilon_large", common::jsonNumber(s.large.epsilon)},
                            {"matrix_disagreement", common::jsonNumber(s.matrix_disagreement)},
                            {"multiplier_disagreement", common::jsonNumber(s.multiplier_disagreement)},
                            {"spectral_radius_disagreement", common::jsonNumber(s.spectral_radius_disagreement)},
                            {"multipliers_large_step", large}};
  }
  if (r.decay_done) {
    const DecayCheck& d = r.decay;
    json traj = json::array();
    for (const auto& t : d.trajectories)
      traj.push_back({{"sign", t.sign},
                      {"ok", t.ok},
                      {"failure", t.failure},
                      {"strides_used", t.strides_used},
                      {"measured", common::jsonNumber(t.measured)},
                      {"measured_state_norm", common::jsonNumber(t.measured_state_norm)},
                      {"deviation", doublesJson(t.deviation)},
                      {"modal_deviation", doublesJson(t.modal_deviation)}});
    j["decay"] = {{"ok", d.ok},
                  {"failure", d.failure},
                  {"dominant", complexJson(d.dominant)},
                  {"predicted", common::jsonNumber(d.predicted)},
                  {"measured", common::jsonNumber(d.measured)},
                  {"measured_state_norm", common::jsonNumber(d.measured_state_norm)},
                  {"fitted", common::jsonNumber(d.fitted)},
                  {"relative_error", common::jsonNumber(d.relative_error)},
                  {"modal_norm", d.modal},
                  {"perturbation", namedJson(d.direction, r.names)},
                  {"trajectories", traj}};
  }
  return j;
}

json toJson(const BasinTable& t, const std::vector<std::string>& names) {
  json points = json::array();
  for (const auto& p : t.points)
    points.push_back({{"offsets", doublesJson(p.offsets)},
                      {"recovered", p.recovered},
                      {"strides", p.strides},
                      {"final_distance", common::jsonNumber(p.final_distance)},
                      {"failure", p.failure}});
  return {{"axes", t.axes},
          {"fixed_point", namedJson(t.fixed_point, names)},
          {"tolerance", common::jsonNumber(t.tolerance)},
          {"max_strides", t.max_strides},
          {"starts", t.points.size()},
          {"recovered", t.recovered},
          {"failed", t.failed},
          {"points", points}};
}

}  // namespace hoptune::poincare
