#include "poincare/floquet.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace hoptune::poincare {

namespace {

using Complex = std::complex<double>;

// Strict weak order: modulus, then imaginary part, then real part, all
// descending. A conjugate pair from EigenSolver has bitwise equal moduli, so
// the pair is ordered by the sign of its imaginary part.
bool before(const Complex& a, const Complex& b) {
  const double ma = std::abs(a), mb = std::abs(b);
  if (ma != mb) return ma > mb;
  if (a.imag() != b.imag()) return a.imag() > b.imag();
  return a.real() > b.real();
}

std::vector<int> sortedOrder(const ::Eigen::VectorXcd& values) {
  std::vector<int> order(static_cast<std::size_t>(values.size()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return before(values[a], values[b]); });
  return order;
}

// Bitwise-deterministic normalization: divide by the first component of
// largest modulus, which makes it exactly 1.
::Eigen::VectorXcd normalized(const ::Eigen::VectorXcd& v) {
  int k = 0;
  for (int i = 1; i < v.size(); ++i)
    if (std::abs(v[i]) > std::abs(v[k])) k = i;
  if (std::abs(v[k]) == 0) return v;
  ::Eigen::VectorXcd out = v / v[k];
  out[k] = Complex(1.0, 0.0);
  return out;
}

}  // namespace

const char* toString(Verdict verdict) {
  switch (verdict) {
    case Verdict::kStable: return "stable";
    case Verdict::kUnstable: return "unstable";
    case Verdict::kMarginal: break;
  }
  return "marginal";
}

std::vector<std::complex<double>> sortedEigenvalues(const ::Eigen::MatrixXd& matrix) {
  if (matrix.rows() != matrix.cols() || matrix.size() == 0 || !matrix.allFinite()) return {};
  ::Eigen::EigenSolver<::Eigen::MatrixXd> solver(matrix, /*computeEigenvectors=*/false);
  if (solver.info() != ::Eigen::Success) return {};
  const ::Eigen::VectorXcd values = solver.eigenvalues();
  std::vector<Complex> out;
  for (int i : sortedOrder(values)) out.push_back(values[i]);
  return out;
}

FloquetResult floquetAnalysis(const ::Eigen::MatrixXd& scaled_jacobian,
                              const ::Eigen::VectorXd& scales,
                              const std::vector<std::string>& names,
                              const FloquetOptions& options) {
  FloquetResult r;
  const int n = static_cast<int>(scaled_jacobian.rows());
  r.neutral_expected = options.expected_neutral;
  if (n == 0 || scaled_jacobian.cols() != n || scales.size() != n ||
      static_cast<int>(names.size()) != n) {
    r.failure = "Floquet: the Jacobian must be square and match the scales and names";
    return r;
  }
  if (!scaled_jacobian.allFinite()) {
    r.failure = "Floquet: the Jacobian has non-finite entries";
    return r;
  }
  if (options.expected_neutral < 0 || options.expected_neutral > n) {
    r.failure = "Floquet: expected_neutral must be in [0, dimension]";
    return r;
  }
  ::Eigen::EigenSolver<::Eigen::MatrixXd> solver(scaled_jacobian, /*computeEigenvectors=*/true);
  if (solver.info() != ::Eigen::Success) {
    r.failure = "Floquet: EigenSolver did not converge";
    return r;
  }
  const ::Eigen::VectorXcd values = solver.eigenvalues();
  const ::Eigen::MatrixXcd vectors = solver.eigenvectors();
  const std::vector<int> order = sortedOrder(values);

  const int components = std::max(1, std::min(options.named_components, n));
  r.modal_basis.resize(n, n);
  for (int k = 0; k < n; ++k) {
    const int src = order[static_cast<std::size_t>(k)];
    Multiplier m;
    m.value = values[src];
    m.modulus = std::abs(m.value);
    m.vector_scaled = normalized(vectors.col(src));
    m.vector = scales.cast<Complex>().asDiagonal() * m.vector_scaled;
    std::vector<int> idx(static_cast<std::size_t>(n));
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
      return std::abs(m.vector_scaled[a]) > std::abs(m.vector_scaled[b]);
    });
    for (int c = 0; c < components; ++c) {
      const int i = idx[static_cast<std::size_t>(c)];
      m.largest.push_back({names[static_cast<std::size_t>(i)], i, m.vector_scaled[i]});
    }
    r.modal_basis.col(k) = m.vector_scaled;
    r.multipliers.push_back(std::move(m));
  }

  // Neutral multipliers: the expected number nearest to 1 + 0i (ties: sorted order).
  std::vector<int> by_distance(static_cast<std::size_t>(n));
  std::iota(by_distance.begin(), by_distance.end(), 0);
  std::stable_sort(by_distance.begin(), by_distance.end(), [&](int a, int b) {
    return std::abs(r.multipliers[a].value - 1.0) < std::abs(r.multipliers[b].value - 1.0);
  });
  for (int c = 0; c < options.expected_neutral; ++c) {
    Multiplier& m = r.multipliers[static_cast<std::size_t>(by_distance[static_cast<std::size_t>(c)])];
    const double distance = std::abs(m.value - 1.0);
    if (distance <= options.neutral_tolerance) {
      m.kind = MultiplierKind::kNeutral;
      m.label = "neutral (" + options.neutral_label + ")";
      ++r.neutral_found;
    } else {
      std::ostringstream msg;
      msg << "expected a neutral (" << options.neutral_label << ") multiplier, but the nearest "
          << "remaining one to 1 is " << m.value.real() << (m.value.imag() < 0 ? " - " : " + ")
          << std::abs(m.value.imag()) << "i (|lambda - 1| = " << distance
          << " > tolerance " << options.neutral_tolerance << "); it counts in the verdict";
      r.warnings.push_back(msg.str());
    }
  }

  r.spectral_radius = r.multipliers.front().modulus;
  for (int k = 0; k < n; ++k) {
    Multiplier& m = r.multipliers[static_cast<std::size_t>(k)];
    if (m.kind == MultiplierKind::kNeutral) continue;
    if (r.dominant < 0) {
      r.dominant = k;
      r.spectral_radius_excluding_neutral = m.modulus;
    }
    if (m.modulus < 1 - options.marginal_tolerance) {
      m.kind = MultiplierKind::kStable;
      m.label = "stable";
    } else if (m.modulus > 1 + options.marginal_tolerance) {
      m.kind = MultiplierKind::kUnstable;
      m.label = "unstable";
    } else {
      m.kind = MultiplierKind::kMarginal;
      m.label = "marginal";
    }
  }
  const double rho = r.spectral_radius_excluding_neutral;
  if (r.dominant < 0) {
    r.verdict = Verdict::kMarginal;
    r.warnings.push_back("every multiplier is neutral: no stability verdict");
  } else if (rho < 1 - options.marginal_tolerance) {
    r.verdict = Verdict::kStable;
  } else if (rho > 1 + options.marginal_tolerance) {
    r.verdict = Verdict::kUnstable;
  } else {
    r.verdict = Verdict::kMarginal;
  }

  // Modal inverse for the decay check: its rows are the left eigenvectors.
  ::Eigen::JacobiSVD<::Eigen::MatrixXcd> svd(r.modal_basis);
  const auto& sv = svd.singularValues();
  r.modal_condition = sv[n - 1] > 0 ? sv[0] / sv[n - 1] : std::numeric_limits<double>::infinity();
  // 1e10: beyond this, V⁻¹ loses more than 10 of the 16 digits (chosen).
  if (r.modal_condition < 1e10) {
    r.modal_inverse = r.modal_basis.fullPivLu().inverse();
  } else {
    r.warnings.push_back("eigenvectors are nearly parallel (condition number " +
                         std::to_string(r.modal_condition) +
                         "): the Jacobian is (nearly) defective; no modal coordinates");
  }
  r.ok = true;
  return r;
}

}  // namespace hoptune::poincare
