#include "poincare/regression_jacobian.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "poincare/floquet.h"

namespace hoptune::poincare {
namespace {

// A double in [0, 1) from the top 53 bits of one draw: the same on every
// platform, unlike std::uniform_real_distribution.
double unitDraw(std::mt19937_64& gen) { return static_cast<double>(gen() >> 11) * 0x1p-53; }

double spectralRadius(const ::Eigen::MatrixXd& s) {
  const auto ev = sortedEigenvalues(s);
  return ev.empty() ? std::numeric_limits<double>::quiet_NaN() : std::abs(ev.front());
}

// Linear interpolation between order statistics (the "type 7" quantile).
double quantile(std::vector<double> sorted_values, double q) {
  if (sorted_values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double pos = q * static_cast<double>(sorted_values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted_values.size() - 1);
  return sorted_values[lo] + (pos - static_cast<double>(lo)) * (sorted_values[hi] - sorted_values[lo]);
}

std::vector<std::uint64_t> bitsOf(const ::Eigen::VectorXd& x) {
  std::vector<std::uint64_t> bits(static_cast<std::size_t>(x.size()));
  static_assert(sizeof(double) == sizeof(std::uint64_t));
  if (x.size() > 0) std::memcpy(bits.data(), x.data(), bits.size() * sizeof(double));
  return bits;
}

}  // namespace

const std::vector<::Eigen::VectorXd>* StrideCache::find(const ::Eigen::VectorXd& start,
                                                        int length) const {
  const auto it = trajectories_.find(bitsOf(start));
  if (it == trajectories_.end() || static_cast<int>(it->second.size()) < length + 1) return nullptr;
  return &it->second;
}

void StrideCache::insert(std::vector<::Eigen::VectorXd> trajectory) {
  if (trajectory.empty()) return;
  auto& kept = trajectories_[bitsOf(trajectory.front())];
  if (trajectory.size() > kept.size()) kept = std::move(trajectory);
}

std::vector<bool> constantCoordinates(const std::vector<::Eigen::VectorXd>& points,
                                      const ::Eigen::VectorXd& scales, double tolerance) {
  std::vector<bool> held(static_cast<std::size_t>(scales.size()), !points.empty());
  for (int i = 0; i < scales.size(); ++i) {
    for (const auto& p : points)
      if (std::abs(p[i] - points.front()[i]) > tolerance * scales[i]) {
        held[static_cast<std::size_t>(i)] = false;
        break;
      }
  }
  return held;
}

RegressionResult regressionJacobian(MapPool& pool, const ::Eigen::VectorXd& center,
                                    const std::vector<bool>& held_in,
                                    const RegressionOptions& o, StrideCache* cache) {
  const int n = pool.dimension();
  const ::Eigen::VectorXd& scales = pool.scales();
  auto invalid = [](const std::string& field, double value, const std::string& range) {
    throw std::invalid_argument("regression option '" + field + "' = " + std::to_string(value) +
                                " is out of range; valid: " + range);
  };
  if (!(o.amplitude > 0 && o.amplitude <= 10)) invalid("amplitude", o.amplitude, "(0, 10]");
  if (o.bootstrap < 0 || o.bootstrap > 100000) invalid("bootstrap", o.bootstrap, "[0, 100000]");
  if (!(o.confidence > 0 && o.confidence < 1)) invalid("confidence", o.confidence, "(0, 1)");
  if (o.lead < 0 || o.lead > 20) invalid("lead", o.lead, "[0, 20]");
  if (!(o.min_explained >= 0 && o.min_explained < 1))
    invalid("min_explained", o.min_explained, "[0, 1)");
  if (o.strides < 1 || o.strides > 20) invalid("strides", o.strides, "[1, 20]");
  if (o.horizon < 1 || o.horizon > 20) invalid("horizon", o.horizon, "[1, 20]");
  if (!held_in.empty() && static_cast<int>(held_in.size()) != n)
    throw std::invalid_argument("regression: 'held' has " + std::to_string(held_in.size()) +
                                " entries for a map of dimension " + std::to_string(n));

  RegressionResult r;
  r.center = center;
  r.held = held_in.empty() ? std::vector<bool>(static_cast<std::size_t>(n), false) : held_in;
  r.amplitude = o.amplitude;
  r.seed = o.seed;
  r.confidence = o.confidence;
  r.lead = o.lead;
  r.strides = o.strides;
  r.horizon = o.horizon;
  if (center.size() != n || !center.allFinite()) {
    r.failure = "regression: the centre is non-finite or of the wrong size";
    return r;
  }
  std::vector<int>& fit = r.fitted;
  if (o.states.empty()) {
    for (int i = 0; i < n; ++i)
      if (!r.held[static_cast<std::size_t>(i)]) fit.push_back(i);
  } else {
    for (const std::string& name : o.states) {
      const int i = pool.indexOf(name);  // throws, naming the valid names
      if (std::find(fit.begin(), fit.end(), i) != fit.end())
        throw std::invalid_argument("regression option 'states' names '" + name + "' twice");
      fit.push_back(i);
    }
  }
  const int m = static_cast<int>(fit.size());
  const int pairs = o.pairs > 0 ? o.pairs : 2 * m;
  if (pairs * o.strides < m + 1)
    invalid("pairs", pairs,
            "at least (free coordinates + 1) / strides (" + std::to_string((m + o.strides) / o.strides) + ")");
  r.pairs = pairs;

  // The cloud: starts 2k and 2k + 1 are z̄ ± a·d_k in the fitted coordinates.
  std::mt19937_64 gen(o.seed);
  ::Eigen::MatrixXd d(pairs, m);
  for (int k = 0; k < pairs; ++k)
    for (int j = 0; j < m; ++j) d(k, j) = 2 * unitDraw(gen) - 1;
  const int h = o.horizon;
  const int starts = 2 * pairs, length = o.lead + o.strides - 1 + h;
  std::vector<std::vector<::Eigen::VectorXd>> traj(static_cast<std::size_t>(starts));
  std::vector<std::string> failure(static_cast<std::size_t>(starts));
  // The starts, and which of them the cache does not hold (those are run).
  std::vector<int> missing;
  for (int i = 0; i < starts; ++i) {
    ::Eigen::VectorXd x = center;
    for (int j = 0; j < m; ++j)
      x[fit[static_cast<std::size_t>(j)]] +=
          (i % 2 == 0 ? 1 : -1) * o.amplitude * d(i / 2, j) * scales[fit[static_cast<std::size_t>(j)]];
    auto& t = traj[static_cast<std::size_t>(i)];
    const std::vector<::Eigen::VectorXd>* kept = cache ? cache->find(x, length) : nullptr;
    if (kept) {
      t.assign(kept->begin(), kept->begin() + length + 1);
      r.reused += length;
    } else {
      t.push_back(std::move(x));
      missing.push_back(i);
    }
  }
  const std::vector<std::string> run_errors =
      pool.parallelFor(static_cast<int>(missing.size()), [&](ReturnMap& map, int task) {
        const std::size_t i = static_cast<std::size_t>(missing[static_cast<std::size_t>(task)]);
        auto& t = traj[i];
        for (int k = 0; k < length; ++k) {
          MapResult step = guardedApply(map, t.back());
          if (!step.ok) {
            failure[i] = step.failure;
            return;
          }
          t.push_back(std::move(step.next));
        }
      });
  std::vector<std::string> errors(static_cast<std::size_t>(starts));
  for (std::size_t task = 0; task < missing.size(); ++task)
    errors[static_cast<std::size_t>(missing[task])] = run_errors[task];
  if (cache)
    for (int i : missing) {
      const std::size_t k = static_cast<std::size_t>(i);
      if (errors[k].empty() && failure[k].empty()) cache->insert(traj[k]);
    }
  r.evaluations = starts * length;
  for (int i = 0; i < starts; ++i) {
    const std::string why = errors[static_cast<std::size_t>(i)].empty()
                                ? failure[static_cast<std::size_t>(i)]
                                : "exception: " + errors[static_cast<std::size_t>(i)];
    if (!why.empty()) {
      r.failure = "regression: start " + std::to_string(i / 2 + 1) + (i % 2 ? "−" : "+") + " of " +
                  std::to_string(pairs) + " pairs failed (" + why +
                  "); the cloud leaves the gait's basin, try a smaller amplitude";
      return r;
    }
  }

  // Least squares, scaled: Y ≈ X B with rows [1, z_j − z̄ (fitted)] and
  // targets z_{j+h} (every coordinate); the rows of pair k are contiguous.
  const int per_pair = 2 * o.strides;
  const int rows = pairs * per_pair;
  r.rows = rows;
  const ::Eigen::VectorXd z_bar = center.cwiseQuotient(scales);
  ::Eigen::MatrixXd X(rows, m + 1), Y(rows, n);
  for (int i = 0; i < starts; ++i)
    for (int k = 0; k < o.strides; ++k) {
      const int row = i * o.strides + k;
      const auto& t = traj[static_cast<std::size_t>(i)];
      const ::Eigen::VectorXd z_in = t[static_cast<std::size_t>(o.lead + k)].cwiseQuotient(scales) - z_bar;
      X(row, 0) = 1;
      for (int j = 0; j < m; ++j) X(row, 1 + j) = z_in[fit[static_cast<std::size_t>(j)]];
      Y.row(row) = t[static_cast<std::size_t>(o.lead + k + h)].cwiseQuotient(scales).transpose();
    }
  auto solve = [&](const ::Eigen::MatrixXd& Xs, const ::Eigen::MatrixXd& Ys, bool* full_rank) {
    ::Eigen::ColPivHouseholderQR<::Eigen::MatrixXd> qr(Xs);
    *full_rank = qr.rank() == m + 1;
    return ::Eigen::MatrixXd(qr.solve(Ys));
  };
  auto block = [&](const ::Eigen::MatrixXd& B) {  // S on the fitted coordinates
    ::Eigen::MatrixXd S(m, m);
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) S(a, b) = B(1 + b, fit[static_cast<std::size_t>(a)]);
    return S;
  };
  bool full_rank = false;
  const ::Eigen::MatrixXd B = solve(X, Y, &full_rank);
  if (!full_rank) {
    r.failure = "regression: the design matrix is rank-deficient (the fitted states do not vary "
                "independently over the cloud)";
    return r;
  }
  {
    const ::Eigen::JacobiSVD<::Eigen::MatrixXd> svd(X.rightCols(m));
    const auto& sv = svd.singularValues();
    r.design_condition = sv[m - 1] > 0 ? sv[0] / sv[m - 1] : INFINITY;
  }
  r.scaled = ::Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < m; ++j) r.scaled.col(fit[static_cast<std::size_t>(j)]) = B.row(1 + j).transpose();
  r.jacobian = scales.asDiagonal() * r.scaled * scales.cwiseInverse().asDiagonal();
  const ::Eigen::VectorXd c_scaled = B.row(0).transpose();
  r.image_center = c_scaled.cwiseProduct(scales);

  const ::Eigen::MatrixXd residual = Y - X * B;
  const int dof = std::max(1, rows - (m + 1));
  r.residual_rms.resize(n);
  r.explained.resize(n);
  for (int i = 0; i < n; ++i) {
    const double ss_res = residual.col(i).squaredNorm();
    const double ss_tot = (Y.col(i).array() - Y.col(i).mean()).square().sum();
    r.residual_rms[i] = std::sqrt(ss_res / dof);
    r.explained[i] = ss_tot > 1e-24 * rows ? 1 - ss_res / ss_tot : std::nan("");
  }
  r.min_explained = o.min_explained;
  r.fit_adequate = true;
  for (int i : fit)
    if (!(r.explained[i] >= o.min_explained)) r.fit_adequate = false;
  const ::Eigen::MatrixXd S_ff = block(B);
  // The per-stride radius of the h-stride fit (a monotone map, so the
  // bootstrap's percentiles transform the same way).
  auto perStride = [h](double rho) { return h == 1 ? rho : std::pow(rho, 1.0 / h); };
  r.spectral_radius = perStride(spectralRadius(S_ff));

  // The affine fit's fixed point: solve on the fitted block, then the other
  // coordinates are their fitted image there.
  ::Eigen::VectorXd c_f(m), zb_f(m);
  for (int j = 0; j < m; ++j) {
    c_f[j] = c_scaled[fit[static_cast<std::size_t>(j)]];
    zb_f[j] = z_bar[fit[static_cast<std::size_t>(j)]];
  }
  ::Eigen::FullPivLU<::Eigen::MatrixXd> lu(::Eigen::MatrixXd::Identity(m, m) - S_ff);
  if (lu.isInvertible()) {
    const ::Eigen::VectorXd w = lu.solve(c_f - zb_f);  // z*_f − z̄_f
    ::Eigen::VectorXd z_star = c_scaled;
    for (int j = 0; j < m; ++j) z_star += B.row(1 + j).transpose() * w[j];
    r.fixed_point = z_star.cwiseProduct(scales);
    r.fixed_point_inside = true;
    for (int j = 0; j < m; ++j) {
      const double offset = w[j];
      if (offset < X.col(1 + j).minCoeff() || offset > X.col(1 + j).maxCoeff())
        r.fixed_point_inside = false;
    }
  }

  // Bootstrap over the pairs (a pair's rows stay together).
  std::mt19937_64 boot(o.seed ^ 0x9e3779b97f4a7c15ULL);
  std::vector<double> radii;
  radii.reserve(static_cast<std::size_t>(o.bootstrap));
  ::Eigen::MatrixXd Xb(rows, m + 1), Yb(rows, n);
  for (int b = 0; b < o.bootstrap; ++b) {
    for (int k = 0; k < pairs; ++k) {
      const int pick = std::min(pairs - 1, static_cast<int>(unitDraw(boot) * pairs));
      Xb.middleRows(per_pair * k, per_pair) = X.middleRows(per_pair * pick, per_pair);
      Yb.middleRows(per_pair * k, per_pair) = Y.middleRows(per_pair * pick, per_pair);
    }
    bool ok_b = false;
    const ::Eigen::MatrixXd Bb = solve(Xb, Yb, &ok_b);
    if (!ok_b) continue;  // too few distinct pairs drawn: no estimate from this resample
    const double rho = perStride(spectralRadius(block(Bb)));
    if (std::isfinite(rho)) radii.push_back(rho);
  }
  r.bootstrap = static_cast<int>(radii.size());
  std::sort(radii.begin(), radii.end());
  r.radius_lower = quantile(radii, (1 - o.confidence) / 2);
  r.radius_upper = quantile(radii, (1 + o.confidence) / 2);
  r.ok = std::isfinite(r.spectral_radius);
  if (!r.ok) r.failure = "regression: the eigenvalues of the fitted map did not converge";
  return r;
}

}  // namespace hoptune::poincare
