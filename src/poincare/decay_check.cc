#include "poincare/decay_check.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace hoptune::poincare {
namespace {

// Why the check cannot run on these inputs, or "".
std::string invalidInputs(int n, const ::Eigen::VectorXd& fixed_point, const FloquetResult& floquet,
                          const DecayOptions& options) {
  if (!floquet.ok) return "decay check: no Floquet analysis (" + floquet.failure + ")";
  if (floquet.dominant < 0) return "decay check: every multiplier is neutral";
  if (fixed_point.size() != n || static_cast<int>(floquet.multipliers.size()) != n)
    return "decay check: fixed point or Floquet analysis of the wrong size";
  if (!(options.amplitude > 0) || options.strides < 1)
    return "decay check: amplitude must be > 0 and strides >= 1";
  return "";
}

// The two norms of a scaled deviation z with the neutral modes removed (see
// the file comment): the modal norm ‖c‖₂ of c = V⁻¹ z with the neutral
// entries zeroed, and the state norm ‖Re(V c)‖₂ (‖z‖₂ when no mode is
// neutral). Without a modal basis both are ‖z‖₂.
class DeviationNorms {
 public:
  DeviationNorms(const FloquetResult& floquet, bool modal) : floquet_(floquet), modal_(modal) {
    for (const Multiplier& mu : floquet.multipliers) {
      neutral_.push_back(mu.kind == MultiplierKind::kNeutral);
      any_neutral_ = any_neutral_ || neutral_.back();
    }
  }

  /// (state norm, modal norm) of z.
  std::pair<double, double> operator()(const ::Eigen::VectorXd& z) const {
    if (!modal_) return std::make_pair(z.norm(), z.norm());
    ::Eigen::VectorXcd c = floquet_.modal_inverse * z.cast<std::complex<double>>();
    for (int k = 0; k < c.size(); ++k)
      if (neutral_[static_cast<std::size_t>(k)]) c[k] = 0;
    const double state = any_neutral_ ? (floquet_.modal_basis * c).real().norm() : z.norm();
    return std::make_pair(state, c.norm());
  }

 private:
  const FloquetResult& floquet_;
  bool modal_;
  std::vector<bool> neutral_;
  bool any_neutral_ = false;
};

// K, the strides of a trajectory that count: those whose end point is
// strictly inside (floor, ceiling), and the first one outside if it is
// above the floor (growth).
int stridesUsed(const std::vector<double>& modal_deviation, const DecayOptions& options) {
  int K = 0;
  for (int k = 1; k < static_cast<int>(modal_deviation.size()); ++k) {
    const double d = modal_deviation[static_cast<std::size_t>(k)];
    if (!(d > options.floor)) break;
    K = k;
    if (!(d < options.ceiling)) break;
  }
  return K;
}

// Runs trajectory `tr` (its sign set) from x* + sign·`direction`, recording
// the deviations d_k until the floor, the ceiling, `options.strides` or a
// map failure, and its per-stride ratios (d_K / d_0)^(1/K) in both norms.
void runTrajectory(ReturnMap& map, const ::Eigen::VectorXd& fixed_point,
                   const ::Eigen::VectorXd& direction, const ::Eigen::VectorXd& inv_scale,
                   const DeviationNorms& norms, const DecayOptions& options, DecayTrajectory& tr) {
  const ::Eigen::VectorXd x0 = fixed_point + tr.sign * direction;
  auto record = [&](const ::Eigen::VectorXd& x) {
    const auto [state, modal] = norms((x - fixed_point).cwiseProduct(inv_scale));
    tr.deviation.push_back(state);
    tr.modal_deviation.push_back(modal);
    tr.points.push_back(x);
    return modal;
  };
  record(x0);
  const Orbit orbit = iterateMap(map, x0, options.strides, [&](int, const ::Eigen::VectorXd& x) {
    const double d = record(x);
    return !(d > options.floor && d < options.ceiling);
  });
  const int K = stridesUsed(tr.modal_deviation, options);
  tr.strides_used = K;
  if (K == 0) {
    tr.failure = orbit.ok ? "no stride ended above the noise floor" : orbit.failure;
    return;
  }
  tr.measured = std::pow(tr.modal_deviation[static_cast<std::size_t>(K)] / tr.modal_deviation[0],
                         1.0 / K);
  tr.measured_state_norm =
      std::pow(tr.deviation[static_cast<std::size_t>(K)] / tr.deviation[0], 1.0 / K);
  tr.ok = true;
  if (!orbit.ok) tr.failure = "stopped by a map failure after " + std::to_string(K) +
                              " strides: " + orbit.failure;
}

// Combines the usable trajectories of `out` (marking those whose task threw,
// from `errors`): `measured` and `measured_state_norm` are the geometric
// means of their ratios, `fitted` is exp of the least-squares slope of
// log d_k (modal) against k over all their points,
//   slope = (m Σk·y − Σk Σy) / (m Σk² − (Σk)²),  y = log d_k.
void combineTrajectories(const std::vector<std::string>& errors, DecayCheck& out) {
  double log_modal = 0, log_state = 0;
  double sxx = 0, sxy = 0, sx = 0, sy = 0, m = 0;
  int used = 0;
  for (std::size_t t = 0; t < out.trajectories.size(); ++t) {
    DecayTrajectory& tr = out.trajectories[t];
    if (!errors[t].empty()) {
      tr.ok = false;
      tr.failure = "exception: " + errors[t];
    }
    if (!tr.ok) continue;
    ++used;
    log_modal += std::log(tr.measured);
    log_state += std::log(tr.measured_state_norm);
    for (int k = 0; k <= tr.strides_used; ++k) {
      const double y = std::log(tr.modal_deviation[static_cast<std::size_t>(k)]);
      sx += k;
      sy += y;
      sxx += static_cast<double>(k) * k;
      sxy += k * y;
      m += 1;
    }
  }
  if (used == 0) {
    out.failure = "decay check: no usable trajectory (" + out.trajectories.front().failure + ")";
    return;
  }
  out.measured = std::exp(log_modal / used);
  out.measured_state_norm = std::exp(log_state / used);
  const double denom = m * sxx - sx * sx;
  out.fitted = denom > 0 ? std::exp((m * sxy - sx * sy) / denom) : out.measured;
  out.relative_error = out.predicted > 0 ? std::abs(out.measured - out.predicted) / out.predicted
                                         : std::numeric_limits<double>::infinity();
  out.ok = true;
}

}  // namespace

DecayCheck checkDecay(MapPool& pool, const ::Eigen::VectorXd& fixed_point,
                      const FloquetResult& floquet, const DecayOptions& options) {
  DecayCheck out;
  out.failure = invalidInputs(pool.dimension(), fixed_point, floquet, options);
  if (!out.failure.empty()) return out;
  const Multiplier& dom = floquet.multipliers[static_cast<std::size_t>(floquet.dominant)];
  out.dominant = dom.value;
  out.predicted = dom.modulus;
  ::Eigen::VectorXd u = dom.vector_scaled.real();
  u /= u.cwiseAbs().maxCoeff();  // The normalized vector has a real 1, so this is nonzero.
  const ::Eigen::VectorXd& scales = pool.scales();
  out.direction = options.amplitude * u.cwiseProduct(scales);
  out.modal = floquet.modal_inverse.size() > 0;

  const DeviationNorms norms(floquet, out.modal);
  const int count = options.both_signs ? 2 : 1;
  out.trajectories.resize(static_cast<std::size_t>(count));
  const ::Eigen::VectorXd inv_scale = scales.cwiseInverse();
  const std::vector<std::string> errors = pool.parallelFor(count, [&](ReturnMap& map, int t) {
    DecayTrajectory& tr = out.trajectories[static_cast<std::size_t>(t)];
    tr.sign = t == 0 ? 1.0 : -1.0;
    runTrajectory(map, fixed_point, out.direction, inv_scale, norms, options, tr);
  });
  combineTrajectories(errors, out);
  return out;
}

}  // namespace hoptune::poincare
