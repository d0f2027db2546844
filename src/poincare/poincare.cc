#include "poincare/poincare.h"

#include <cmath>
#include <utility>

namespace hoptune::poincare {

namespace {

using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json complexJson(const std::complex<double>& z) {
  return {{"re", number(z.real())}, {"im", number(z.imag())}};
}

json vectorJson(const ::Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(number(v[i]));
  return a;
}

json doublesJson(const std::vector<double>& v) {
  json a = json::array();
  for (double d : v) a.push_back(number(d));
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
    largest.push_back({{"name", c.name}, {"re", number(c.value.real())},
                       {"im", number(c.value.imag())}, {"abs", number(std::abs(c.value))}});
  return {{"re", number(m.value.real())},
          {"im", number(m.value.imag())},
          {"modulus", number(m.modulus)},
          {"class", m.label},
          {"eigenvector_scaled", vec},
          {"eigenvector", vec_units},
          {"largest_components", largest}};
}

}  // namespace

json namedJson(const ::Eigen::VectorXd& v, const std::vector<std::string>& names) {
  json o = json::object();
  for (int i = 0; i < v.size() && i < static_cast<int>(names.size()); ++i)
    o[names[static_cast<std::size_t>(i)]] = number(v[i]);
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
  const bool study = options.step_study_factor > 0 && options.step_study_factor != 1;
  std::vector<double> eps{options.epsilon};
  if (study) eps.push_back(options.step_study_factor * options.epsilon);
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
                      {"scale", number(i < static_cast<std::size_t>(r.scales.size())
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
                      {"residual", number(fp.residual)},
                      {"residual_history", doublesJson(fp.residual_history)},
                      {"pre_iterations", fp.pre_iterations},
                      {"newton_iterations", fp.iterations},
                      {"map_evaluations", fp.evaluations},
                      {"held", fp.held}};
  j["period"] = number(fp.period);
  j["residual"] = number(fp.residual);

  if (r.jacobian.ok) {
    j["jacobian"] = {{"epsilon", number(r.jacobian.epsilon)},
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
    j["spectral_radius"] = number(f.spectral_radius);
    j["spectral_radius_excluding_neutral"] = number(f.spectral_radius_excluding_neutral);
    j["verdict"] = toString(f.verdict);
    j["neutral_expected"] = f.neutral_expected;
    j["neutral_found"] = f.neutral_found;
    j["modal_condition"] = number(f.modal_condition);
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
                            {"epsilon_small", number(s.small.epsilon)},
                            {"epsilon_large", number(s.large.epsilon)},
                            {"matrix_disagreement", number(s.matrix_disagreement)},
                            {"multiplier_disagreement", number(s.multiplier_disagreement)},
                            {"spectral_radius_disagreement", number(s.spectral_radius_disagreement)},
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
                      {"measured", number(t.measured)},
                      {"measured_state_norm", number(t.measured_state_norm)},
                      {"deviation", doublesJson(t.deviation)},
                      {"modal_deviation", doublesJson(t.modal_deviation)}});
    j["decay"] = {{"ok", d.ok},
                  {"failure", d.failure},
                  {"dominant", complexJson(d.dominant)},
                  {"predicted", number(d.predicted)},
                  {"measured", number(d.measured)},
                  {"measured_state_norm", number(d.measured_state_norm)},
                  {"fitted", number(d.fitted)},
                  {"relative_error", number(d.relative_error)},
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
                      {"final_distance", number(p.final_distance)},
                      {"failure", p.failure}});
  return {{"axes", t.axes},
          {"fixed_point", namedJson(t.fixed_point, names)},
          {"tolerance", number(t.tolerance)},
          {"max_strides", t.max_strides},
          {"starts", t.points.size()},
          {"recovered", t.recovered},
          {"failed", t.failed},
          {"points", points}};
}

}  // namespace hoptune::poincare
