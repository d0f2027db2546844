#include "optimize/regression_jacobian.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "optimize/floquet.h"

namespace hoptune::optimize {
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

}  // namespace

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
                                    const RegressionOptions& o) {
  const int n = pool.dimension();
  const ::Eigen::VectorXd& scales = pool.scales();
  auto invalid = [](const std::string& field, double value, const std::string& range) {
    throw std::invalid_argument("regression option '" + field + "' = " + std::to_string(value) +
                                " is out of range; valid: " + range);
  };
  if (!(o.amplitude > 0 && o.amplitude <= 10)) invalid("amplitude", o.amplitude, "(0, 10]");
  if (o.bootstrap < 0 || o.bootstrap > 100000) invalid("bootstrap", o.bootstrap, "[0, 100000]");
  if (!(o.confidence > 0 && o.confidence < 1)) invalid("confidence", o.confidence, "(0, 1)");
  if (!held_in.empty() && static_cast<int>(held_in.size()) != n)
    throw std::invalid_argument("regression: 'held' has " + std::to_string(held_in.size()) +
                                " entries for a map of dimension " + std::to_string(n));

  RegressionResult r;
  r.center = center;
  r.held = held_in.empty() ? std::vector<bool>(static_cast<std::size_t>(n), false) : held_in;
  r.amplitude = o.amplitude;
  r.confidence = o.confidence;
  if (center.size() != n || !center.allFinite()) {
    r.failure = "regression: the centre is non-finite or of the wrong size";
    return r;
  }
  std::vector<int> free;
  for (int i = 0; i < n; ++i)
    if (!r.held[static_cast<std::size_t>(i)]) free.push_back(i);
  const int m = static_cast<int>(free.size());
  const int pairs = o.pairs > 0 ? o.pairs : 2 * m;
  if (pairs < m + 1)
    invalid("pairs", pairs, "at least the free coordinates + 1 (" + std::to_string(m + 1) + ")");
  r.pairs = pairs;

  // The cloud: pair k is z̄ ± a·d_k in the free coordinates.
  std::mt19937_64 gen(o.seed);
  ::Eigen::MatrixXd d(pairs, m);
  for (int k = 0; k < pairs; ++k)
    for (int j = 0; j < m; ++j) d(k, j) = 2 * unitDraw(gen) - 1;
  std::vector<::Eigen::VectorXd> points;
  points.reserve(static_cast<std::size_t>(2 * pairs));
  for (int k = 0; k < pairs; ++k)
    for (int side = 0; side < 2; ++side) {
      ::Eigen::VectorXd p = center;
      for (int j = 0; j < m; ++j)
        p[free[static_cast<std::size_t>(j)]] +=
            (side == 0 ? 1 : -1) * o.amplitude * d(k, j) * scales[free[static_cast<std::size_t>(j)]];
      points.push_back(std::move(p));
    }
  const std::vector<MapResult> results = pool.applyAll(points);
  r.evaluations = static_cast<int>(points.size());
  for (std::size_t i = 0; i < results.size(); ++i)
    if (!results[i].ok) {
      r.failure = "regression: stride " + std::to_string(i / 2 + 1) + (i % 2 ? "−" : "+") + " of " +
                  std::to_string(pairs) + " pairs failed (" + results[i].failure +
                  "); the cloud leaves the gait's basin, try a smaller amplitude";
      return r;
    }

  // Least squares, scaled: Y ≈ X B with rows [1, ±a d_k] and Y rows D⁻¹P(x).
  const int rows = 2 * pairs;
  ::Eigen::MatrixXd X(rows, m + 1), Y(rows, n);
  for (int i = 0; i < rows; ++i) {
    const double sign = i % 2 == 0 ? 1 : -1;
    X(i, 0) = 1;
    X.row(i).tail(m) = sign * o.amplitude * d.row(i / 2);
    Y.row(i) = results[static_cast<std::size_t>(i)].next.cwiseQuotient(scales).transpose();
  }
  auto fit = [&](const ::Eigen::MatrixXd& Xs, const ::Eigen::MatrixXd& Ys, bool* full_rank) {
    ::Eigen::ColPivHouseholderQR<::Eigen::MatrixXd> qr(Xs);
    *full_rank = qr.rank() == m + 1;
    return ::Eigen::MatrixXd(qr.solve(Ys));
  };
  auto toS = [&](const ::Eigen::MatrixXd& B) {
    ::Eigen::MatrixXd S = ::Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j < m; ++j) S.col(free[static_cast<std::size_t>(j)]) = B.row(1 + j).transpose();
    return S;
  };
  bool full_rank = false;
  const ::Eigen::MatrixXd B = fit(X, Y, &full_rank);
  if (!full_rank) {
    r.failure = "regression: the cloud's design matrix is rank-deficient";
    return r;
  }
  r.scaled = toS(B);
  const ::Eigen::VectorXd D = scales;
  r.jacobian = D.asDiagonal() * r.scaled * D.cwiseInverse().asDiagonal();
  const ::Eigen::VectorXd c_scaled = B.row(0).transpose();
  r.image_center = c_scaled.cwiseProduct(D);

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
  r.spectral_radius = spectralRadius(r.scaled);

  const ::Eigen::VectorXd z_bar = center.cwiseQuotient(D);
  const ::Eigen::MatrixXd I_S = ::Eigen::MatrixXd::Identity(n, n) - r.scaled;
  ::Eigen::FullPivLU<::Eigen::MatrixXd> lu(I_S);
  if (lu.isInvertible()) r.fixed_point = (z_bar + lu.solve(c_scaled - z_bar)).cwiseProduct(D);

  // Bootstrap over the pairs (a pair's two rows stay together).
  std::mt19937_64 boot(o.seed ^ 0x9e3779b97f4a7c15ULL);
  std::vector<double> radii;
  radii.reserve(static_cast<std::size_t>(o.bootstrap));
  for (int b = 0; b < o.bootstrap; ++b) {
    ::Eigen::MatrixXd Xb(rows, m + 1), Yb(rows, n);
    for (int k = 0; k < pairs; ++k) {
      const int pick = std::min(pairs - 1, static_cast<int>(unitDraw(boot) * pairs));
      Xb.middleRows(2 * k, 2) = X.middleRows(2 * pick, 2);
      Yb.middleRows(2 * k, 2) = Y.middleRows(2 * pick, 2);
    }
    bool ok_b = false;
    const ::Eigen::MatrixXd Bb = fit(Xb, Yb, &ok_b);
    if (!ok_b) continue;  // too few distinct pairs drawn: no estimate from this resample
    const double rho = spectralRadius(toS(Bb));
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

}  // namespace hoptune::optimize
