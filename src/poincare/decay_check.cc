#include "poincare/decay_check.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace hoptune::poincare {

DecayCheck checkDecay(MapPool& pool, const ::Eigen::VectorXd& fixed_point,
                      const FloquetResult& floquet, const DecayOptions& options) {
  DecayCheck out;
  const int n = pool.dimension();
  if (!floquet.ok) {
    out.failure = "decay check: no Floquet analysis (" + floquet.failure + ")";
    return out;
  }
  if (floquet.dominant < 0) {
    out.failure = "decay check: every multiplier is neutral";
    return out;
  }
  if (fixed_point.size() != n || static_cast<int>(floquet.multipliers.size()) != n) {
    out.failure = "decay check: fixed point or Floquet analysis of the wrong size";
    return out;
  }
  if (!(options.amplitude > 0) || options.strides < 1) {
    out.failure = "decay check: amplitude must be > 0 and strides >= 1";
    return out;
  }
  const Multiplier& dom = floquet.multipliers[static_cast<std::size_t>(floquet.dominant)];
  out.dominant = dom.value;
  out.predicted = dom.modulus;
  ::Eigen::VectorXd u = dom.vector_scaled.real();
  u /= u.cwiseAbs().maxCoeff();  // The normalized vector has a real 1, so this is nonzero.
  const ::Eigen::VectorXd& scales = pool.scales();
  out.direction = options.amplitude * u.cwiseProduct(scales);
  out.modal = floquet.modal_inverse.size() > 0;

  std::vector<bool> neutral(static_cast<std::size_t>(n), false);
  bool any_neutral = false;
  for (int k = 0; k < n; ++k) {
    neutral[static_cast<std::size_t>(k)] =
        floquet.multipliers[static_cast<std::size_t>(k)].kind == MultiplierKind::kNeutral;
    any_neutral = any_neutral || neutral[static_cast<std::size_t>(k)];
  }
  // (state norm, modal norm) of a scaled deviation, neutral modes removed.
  auto norms = [&](const ::Eigen::VectorXd& z) {
    if (!out.modal) return std::make_pair(z.norm(), z.norm());
    ::Eigen::VectorXcd c = floquet.modal_inverse * z.cast<std::complex<double>>();
    for (int k = 0; k < n; ++k)
      if (neutral[static_cast<std::size_t>(k)]) c[k] = 0;
    const double state =
        any_neutral ? (floquet.modal_basis * c).real().norm() : z.norm();
    return std::make_pair(state, c.norm());
  };

  const int count = options.both_signs ? 2 : 1;
  out.trajectories.resize(static_cast<std::size_t>(count));
  const ::Eigen::VectorXd inv_scale = scales.cwiseInverse();
  const std::vector<std::string> errors = pool.parallelFor(count, [&](ReturnMap& map, int t) {
    DecayTrajectory& tr = out.trajectories[static_cast<std::size_t>(t)];
    tr.sign = t == 0 ? 1.0 : -1.0;
    const ::Eigen::VectorXd x0 = fixed_point + tr.sign * out.direction;
    auto record = [&](const ::Eigen::VectorXd& x) {
      const auto [state, modal] = norms((x - fixed_point).cwiseProduct(inv_scale));
      tr.deviation.push_back(state);
      tr.modal_deviation.push_back(modal);
      return modal;
    };
    record(x0);
    const Orbit orbit = iterateMap(map, x0, options.strides, [&](int, const ::Eigen::VectorXd& x) {
      const double d = record(x);
      return !(d > options.floor && d < options.ceiling);
    });
    // K = strides whose end point is strictly inside (floor, ceiling); the
    // first one outside still counts if it is above the floor (growth).
    int K = 0;
    for (int k = 1; k < static_cast<int>(tr.modal_deviation.size()); ++k) {
      const double d = tr.modal_deviation[static_cast<std::size_t>(k)];
      if (!(d > options.floor)) break;
      K = k;
      if (!(d < options.ceiling)) break;
    }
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
  });

  double log_modal = 0, log_state = 0;
  double sxx = 0, sxy = 0, sx = 0, sy = 0, m = 0;
  int used = 0;
  for (int t = 0; t < count; ++t) {
    DecayTrajectory& tr = out.trajectories[static_cast<std::size_t>(t)];
    if (!errors[static_cast<std::size_t>(t)].empty()) {
      tr.ok = false;
      tr.failure = "exception: " + errors[static_cast<std::size_t>(t)];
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
    return out;
  }
  out.measured = std::exp(log_modal / used);
  out.measured_state_norm = std::exp(log_state / used);
  const double denom = m * sxx - sx * sx;
  out.fitted = denom > 0 ? std::exp((m * sxy - sx * sy) / denom) : out.measured;
  out.relative_error = out.predicted > 0 ? std::abs(out.measured - out.predicted) / out.predicted
                                         : std::numeric_limits<double>::infinity();
  out.ok = true;
  return out;
}

}  // namespace hoptune::poincare
