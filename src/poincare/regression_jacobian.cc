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

[[noreturn]] void invalidOption(const std::string& field, double value, const std::string& range) {
  throw std::invalid_argument("regression option '" + field + "' = " + std::to_string(value) +
                              " is out of range; valid: " + range);
}

// Throws std::invalid_argument, naming the field, for an option outside the
// range RegressionOptions gives, or a `held` mask not of dimension `n`.
void checkOptions(const RegressionOptions& o, int n, const std::vector<bool>& held) {
  if (!(o.amplitude > 0 && o.amplitude <= 10)) invalidOption("amplitude", o.amplitude, "(0, 10]");
  if (o.bootstrap < 0 || o.bootstrap > 100000) invalidOption("bootstrap", o.bootstrap, "[0, 100000]");
  if (!(o.confidence > 0 && o.confidence < 1)) invalidOption("confidence", o.confidence, "(0, 1)");
  if (o.lead < 0 || o.lead > 20) invalidOption("lead", o.lead, "[0, 20]");
  if (!(o.min_explained >= 0 && o.min_explained < 1))
    invalidOption("min_explained", o.min_explained, "[0, 1)");
  if (o.strides < 1 || o.strides > 20) invalidOption("strides", o.strides, "[1, 20]");
  if (o.horizon < 1 || o.horizon > 20) invalidOption("horizon", o.horizon, "[1, 20]");
  if (!held.empty() && static_cast<int>(held.size()) != n)
    throw std::invalid_argument("regression: 'held' has " + std::to_string(held.size()) +
                                " entries for a map of dimension " + std::to_string(n));
}

// The indices of the fitted coordinates: those `states` names, in its order,
// or (empty `states`) every coordinate that is not held. Throws
// std::invalid_argument for an unknown or repeated name.
std::vector<int> fittedCoordinates(const MapPool& pool, const std::vector<bool>& held,
                                   const std::vector<std::string>& states) {
  std::vector<int> fit;
  if (states.empty()) {
    for (int i = 0; i < pool.dimension(); ++i)
      if (!held[static_cast<std::size_t>(i)]) fit.push_back(i);
    return fit;
  }
  for (const std::string& name : states) {
    const int i = pool.indexOf(name);  // throws, naming the valid names
    if (std::find(fit.begin(), fit.end(), i) != fit.end())
      throw std::invalid_argument("regression option 'states' names '" + name + "' twice");
    fit.push_back(i);
  }
  return fit;
}

// The cloud's starts: 2k and 2k + 1 are z̄ ± a·d_k in the fitted coordinates,
// with d_k (k < pairs) uniform in the unit hypercube [−1, 1]^m. The
// directions are drawn row by row from one stream seeded with `seed`, so the
// cloud of N pairs is the first 2N starts of any larger cloud.
std::vector<::Eigen::VectorXd> cloudStarts(const ::Eigen::VectorXd& center,
                                           const ::Eigen::VectorXd& scales,
                                           const std::vector<int>& fit, int pairs,
                                           double amplitude, std::uint64_t seed) {
  const int m = static_cast<int>(fit.size());
  std::mt19937_64 gen(seed);
  ::Eigen::MatrixXd d(pairs, m);
  for (int k = 0; k < pairs; ++k)
    for (int j = 0; j < m; ++j) d(k, j) = 2 * unitDraw(gen) - 1;
  std::vector<::Eigen::VectorXd> starts;
  for (int i = 0; i < 2 * pairs; ++i) {
    ::Eigen::VectorXd x = center;
    for (int j = 0; j < m; ++j)
      x[fit[static_cast<std::size_t>(j)]] +=
          (i % 2 == 0 ? 1 : -1) * amplitude * d(i / 2, j) * scales[fit[static_cast<std::size_t>(j)]];
    starts.push_back(std::move(x));
  }
  return starts;
}

// The strides of a cloud: for each start, the start and the `length`
// states the map takes it to.
struct CloudRun {
  std::vector<std::vector<::Eigen::VectorXd>> trajectories;
  std::vector<std::string> failures;  // per start: "", or why a stride failed
  int reused = 0;                     // strides taken from the cache
};

// Runs `length` strides from each start, in parallel on the pool, except
// for the starts `cache` holds (their strides are taken from it); the
// trajectories of the new starts whose every stride succeeded are added to
// the cache.
CloudRun runCloud(MapPool& pool, std::vector<::Eigen::VectorXd> starts, int length,
                  StrideCache* cache) {
  const std::size_t count = starts.size();
  CloudRun run;
  run.trajectories.resize(count);
  std::vector<std::string> failure(count);
  std::vector<int> missing;  // the starts that are run
  for (std::size_t i = 0; i < count; ++i) {
    auto& t = run.trajectories[i];
    const std::vector<::Eigen::VectorXd>* kept = cache ? cache->find(starts[i], length) : nullptr;
    if (kept) {
      t.assign(kept->begin(), kept->begin() + length + 1);
      run.reused += length;
    } else {
      t.push_back(std::move(starts[i]));
      missing.push_back(static_cast<int>(i));
    }
  }
  const std::vector<std::string> errors =
      pool.parallelFor(static_cast<int>(missing.size()), [&](ReturnMap& map, int task) {
        const std::size_t i = static_cast<std::size_t>(missing[static_cast<std::size_t>(task)]);
        auto& t = run.trajectories[i];
        for (int k = 0; k < length; ++k) {
          MapResult step = guardedApply(map, t.back());
          if (!step.ok) {
            failure[i] = step.failure;
            return;
          }
          t.push_back(std::move(step.next));
        }
      });
  run.failures.resize(count);
  for (std::size_t task = 0; task < missing.size(); ++task) {
    const std::size_t i = static_cast<std::size_t>(missing[task]);
    run.failures[i] = errors[task].empty() ? failure[i] : "exception: " + errors[task];
    if (cache && run.failures[i].empty()) cache->insert(run.trajectories[i]);
  }
  return run;
}

// The least-squares problem Y ≈ X B of the fit, in scaled units: for every
// recorded pair (z_j, z_{j+h}) of every start, a row [1, z_j − z̄] of X (the
// fitted coordinates of the input) and the row z_{j+h} of Y (every
// coordinate of the image). The rows of the two starts of a pair are
// contiguous, 2·strides of them.
struct Design {
  ::Eigen::MatrixXd X, Y;
};

Design designOf(const std::vector<std::vector<::Eigen::VectorXd>>& traj,
                const ::Eigen::VectorXd& z_bar, const ::Eigen::VectorXd& scales,
                const std::vector<int>& fit, const RegressionOptions& o) {
  const int m = static_cast<int>(fit.size());
  const int rows = static_cast<int>(traj.size()) * o.strides;
  Design design{::Eigen::MatrixXd(rows, m + 1), ::Eigen::MatrixXd(rows, scales.size())};
  for (int i = 0; i < static_cast<int>(traj.size()); ++i)
    for (int k = 0; k < o.strides; ++k) {
      const int row = i * o.strides + k;
      const auto& t = traj[static_cast<std::size_t>(i)];
      const ::Eigen::VectorXd z_in = t[static_cast<std::size_t>(o.lead + k)].cwiseQuotient(scales) - z_bar;
      design.X(row, 0) = 1;
      for (int j = 0; j < m; ++j) design.X(row, 1 + j) = z_in[fit[static_cast<std::size_t>(j)]];
      design.Y.row(row) =
          t[static_cast<std::size_t>(o.lead + k + o.horizon)].cwiseQuotient(scales).transpose();
    }
  return design;
}

// B minimizing ‖X B − Y‖_F (column-pivoted Householder QR); `full_rank`
// tells whether X has full column rank, without which B is not unique.
::Eigen::MatrixXd leastSquares(const ::Eigen::MatrixXd& X, const ::Eigen::MatrixXd& Y,
                               bool* full_rank) {
  ::Eigen::ColPivHouseholderQR<::Eigen::MatrixXd> qr(X);
  *full_rank = qr.rank() == X.cols();
  return ::Eigen::MatrixXd(qr.solve(Y));
}

// S on the fitted coordinates, S_ab = ∂z'_{fit a}/∂z_{fit b}: the rows 1…m
// of B (row 0 is the constant c), at the columns of the fitted outputs.
::Eigen::MatrixXd fittedBlock(const ::Eigen::MatrixXd& B, const std::vector<int>& fit) {
  const int m = static_cast<int>(fit.size());
  ::Eigen::MatrixXd S(m, m);
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b) S(a, b) = B(1 + b, fit[static_cast<std::size_t>(a)]);
  return S;
}

// The per-stride radius ρ^(1/h) of an h-stride fit's radius ρ (a monotone
// map, so the bootstrap's percentiles transform the same way).
double perStride(double rho, int h) { return h == 1 ? rho : std::pow(rho, 1.0 / h); }

// The fit's residual RMS per output (over rows − (m + 1) degrees of
// freedom) and the explained variance R² = 1 − SS_res / SS_tot (NaN for an
// output that does not vary), and whether every fitted output explains at
// least min_explained.
void setFitQuality(const Design& design, const ::Eigen::MatrixXd& B, double min_explained,
                   RegressionResult& r) {
  const ::Eigen::MatrixXd& X = design.X;
  const ::Eigen::MatrixXd& Y = design.Y;
  const int rows = static_cast<int>(X.rows()), n = static_cast<int>(Y.cols());
  const ::Eigen::MatrixXd residual = Y - X * B;
  const int dof = std::max(1, rows - static_cast<int>(X.cols()));
  r.residual_rms.resize(n);
  r.explained.resize(n);
  for (int i = 0; i < n; ++i) {
    const double ss_res = residual.col(i).squaredNorm();
    const double ss_tot = (Y.col(i).array() - Y.col(i).mean()).square().sum();
    r.residual_rms[i] = std::sqrt(ss_res / dof);
    r.explained[i] = ss_tot > 1e-24 * rows ? 1 - ss_res / ss_tot : std::nan("");
  }
  r.min_explained = min_explained;
  r.fit_adequate = true;
  for (int i : r.fitted)
    if (!(r.explained[i] >= min_explained)) r.fit_adequate = false;
}

// The affine fit's fixed point, ẑ* = z̄ + (I − S)⁻¹ (c − z̄) on the fitted
// block (c = `c_scaled`, B's constant row; the other coordinates are their
// fitted image there), and whether it lies inside the range of the fitted
// inputs X; nothing if I − S is singular.
void setAffineFixedPoint(const ::Eigen::MatrixXd& B, const ::Eigen::MatrixXd& S_ff,
                         const ::Eigen::VectorXd& c_scaled, const ::Eigen::VectorXd& z_bar,
                         const ::Eigen::MatrixXd& X, const ::Eigen::VectorXd& scales,
                         RegressionResult& r) {
  const std::vector<int>& fit = r.fitted;
  const int m = static_cast<int>(fit.size());
  ::Eigen::VectorXd c_f(m), zb_f(m);
  for (int j = 0; j < m; ++j) {
    c_f[j] = c_scaled[fit[static_cast<std::size_t>(j)]];
    zb_f[j] = z_bar[fit[static_cast<std::size_t>(j)]];
  }
  ::Eigen::FullPivLU<::Eigen::MatrixXd> lu(::Eigen::MatrixXd::Identity(m, m) - S_ff);
  if (!lu.isInvertible()) return;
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

// The per-stride radii of `resamples` bootstrap refits, sorted: each draws
// `pairs` pairs with replacement (a pair's rows stay together) from a stream
// seeded from `seed`; a resample with too few distinct pairs for a full-rank
// fit gives no radius.
std::vector<double> bootstrapRadii(const Design& design, const std::vector<int>& fit, int pairs,
                                   int horizon, std::uint64_t seed, int resamples) {
  const ::Eigen::MatrixXd& X = design.X;
  const ::Eigen::MatrixXd& Y = design.Y;
  const int per_pair = static_cast<int>(X.rows()) / pairs;
  std::mt19937_64 boot(seed ^ 0x9e3779b97f4a7c15ULL);
  std::vector<double> radii;
  radii.reserve(static_cast<std::size_t>(resamples));
  ::Eigen::MatrixXd Xb(X.rows(), X.cols()), Yb(Y.rows(), Y.cols());
  for (int b = 0; b < resamples; ++b) {
    for (int k = 0; k < pairs; ++k) {
      const int pick = std::min(pairs - 1, static_cast<int>(unitDraw(boot) * pairs));
      Xb.middleRows(per_pair * k, per_pair) = X.middleRows(per_pair * pick, per_pair);
      Yb.middleRows(per_pair * k, per_pair) = Y.middleRows(per_pair * pick, per_pair);
    }
    bool ok_b = false;
    const ::Eigen::MatrixXd Bb = leastSquares(Xb, Yb, &ok_b);
    if (!ok_b) continue;  // too few distinct pairs drawn: no estimate from this resample
    const double rho = perStride(spectralRadius(fittedBlock(Bb, fit)), horizon);
    if (std::isfinite(rho)) radii.push_back(rho);
  }
  std::sort(radii.begin(), radii.end());
  return radii;
}

// Fits the cloud's trajectories (see the file comment) into `r`, whose
// centre, fitted coordinates and pairs are set.
void fitCloud(const std::vector<std::vector<::Eigen::VectorXd>>& traj,
              const ::Eigen::VectorXd& scales, const RegressionOptions& o, RegressionResult& r) {
  const std::vector<int>& fit = r.fitted;
  const int n = static_cast<int>(scales.size()), m = static_cast<int>(fit.size());
  const ::Eigen::VectorXd z_bar = r.center.cwiseQuotient(scales);
  const Design design = designOf(traj, z_bar, scales, fit, o);
  r.rows = static_cast<int>(design.X.rows());
  bool full_rank = false;
  const ::Eigen::MatrixXd B = leastSquares(design.X, design.Y, &full_rank);
  if (!full_rank) {
    r.failure = "regression: the design matrix is rank-deficient (the fitted states do not vary "
                "independently over the cloud)";
    return;
  }
  {
    const ::Eigen::JacobiSVD<::Eigen::MatrixXd> svd(design.X.rightCols(m));
    const auto& sv = svd.singularValues();
    r.design_condition = sv[m - 1] > 0 ? sv[0] / sv[m - 1] : INFINITY;
  }
  r.scaled = ::Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < m; ++j) r.scaled.col(fit[static_cast<std::size_t>(j)]) = B.row(1 + j).transpose();
  r.jacobian = scales.asDiagonal() * r.scaled * scales.cwiseInverse().asDiagonal();
  const ::Eigen::VectorXd c_scaled = B.row(0).transpose();
  r.image_center = c_scaled.cwiseProduct(scales);
  setFitQuality(design, B, o.min_explained, r);
  const ::Eigen::MatrixXd S_ff = fittedBlock(B, fit);
  r.spectral_radius = perStride(spectralRadius(S_ff), o.horizon);
  setAffineFixedPoint(B, S_ff, c_scaled, z_bar, design.X, scales, r);

  const std::vector<double> radii =
      bootstrapRadii(design, fit, r.pairs, o.horizon, o.seed, o.bootstrap);
  r.bootstrap = static_cast<int>(radii.size());
  r.radius_lower = quantile(radii, (1 - o.confidence) / 2);
  r.radius_upper = quantile(radii, (1 + o.confidence) / 2);
  r.ok = std::isfinite(r.spectral_radius);
  if (!r.ok) r.failure = "regression: the eigenvalues of the fitted map did not converge";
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
  checkOptions(o, n, held_in);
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
  r.fitted = fittedCoordinates(pool, r.held, o.states);
  const int m = static_cast<int>(r.fitted.size());
  const int pairs = o.pairs > 0 ? o.pairs : 2 * m;
  if (pairs * o.strides < m + 1)
    invalidOption("pairs", pairs,
                  "at least (free coordinates + 1) / strides (" +
                      std::to_string((m + o.strides) / o.strides) + ")");
  r.pairs = pairs;

  const int length = o.lead + o.strides - 1 + o.horizon;
  const CloudRun cloud =
      runCloud(pool, cloudStarts(center, pool.scales(), r.fitted, pairs, o.amplitude, o.seed),
               length, cache);
  r.reused = cloud.reused;
  r.evaluations = 2 * pairs * length;
  for (int i = 0; i < 2 * pairs; ++i) {
    const std::string& why = cloud.failures[static_cast<std::size_t>(i)];
    if (!why.empty()) {
      r.failure = "regression: start " + std::to_string(i / 2 + 1) + (i % 2 ? "−" : "+") + " of " +
                  std::to_string(pairs) + " pairs failed (" + why +
                  "); the cloud leaves the gait's basin, try a smaller amplitude";
      return r;
    }
  }
  fitCloud(cloud.trajectories, pool.scales(), o, r);
  return r;
}

}  // namespace hoptune::poincare
