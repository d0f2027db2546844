#pragma once
/// @file
/// Test support: small closed-form return maps for the unit tests of the
/// analysis (exact Jacobians and multipliers), and a helper that makes a
/// MapFactory from a lambda.

#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "poincare/return_map.h"

namespace hoptune::poincare::testing {

/// A map given by a function; period 1 unless the function sets it.
class FunctionMap : public ReturnMap {
 public:
  using Fn = std::function<MapResult(const ::Eigen::VectorXd&)>;
  FunctionMap(std::vector<std::string> names, ::Eigen::VectorXd scales, Fn fn)
      : names_(std::move(names)), scales_(std::move(scales)), fn_(std::move(fn)) {}
  int dimension() const override { return static_cast<int>(names_.size()); }
  std::vector<std::string> stateNames() const override { return names_; }
  ::Eigen::VectorXd stateScales() const override { return scales_; }
  MapResult apply(const ::Eigen::VectorXd& x) override { return fn_(x); }

 private:
  std::vector<std::string> names_;
  ::Eigen::VectorXd scales_;
  Fn fn_;
};

inline MapFactory functionFactory(std::vector<std::string> names, ::Eigen::VectorXd scales,
                                  FunctionMap::Fn fn) {
  return [=] { return std::make_unique<FunctionMap>(names, scales, fn); };
}

/// Affine map P(x) = x* + A (x − x*): its Jacobian is A everywhere.
inline MapFactory affineFactory(const ::Eigen::MatrixXd& A, const ::Eigen::VectorXd& x_star,
                                std::vector<std::string> names, ::Eigen::VectorXd scales) {
  return functionFactory(std::move(names), std::move(scales), [A, x_star](const ::Eigen::VectorXd& x) {
    return MapResult::success(x_star + A * (x - x_star), 1.0);
  });
}

/// The Hénon map P(x, y) = (1 − a x² + y, b x) (M. Hénon, Commun. Math. Phys.
/// 50 (1976) 69–77), a = 1.4, b = 0.3. Quadratic, so central differences are
/// exact up to round-off. Period: 1 + x² (to test the period gradient 2x, 0).
struct Henon {
  double a = 1.4, b = 0.3;
  /// The fixed point with x > 0: a x² + (1 − b) x − 1 = 0.
  ::Eigen::Vector2d fixedPoint() const {
    const double x = (-(1 - b) + std::sqrt((1 - b) * (1 - b) + 4 * a)) / (2 * a);
    return {x, b * x};
  }
  ::Eigen::Matrix2d jacobian(const ::Eigen::Vector2d& p) const {
    ::Eigen::Matrix2d J;
    J << -2 * a * p[0], 1, b, 0;
    return J;
  }
  MapFactory factory() const {
    const double A = a, B = b;
    return functionFactory({"x", "y"}, ::Eigen::Vector2d(1.0, 1.0), [A, B](const ::Eigen::VectorXd& p) {
      ::Eigen::VectorXd q(2);
      q << 1 - A * p[0] * p[0] + p[1], B * p[0];
      return MapResult::success(q, 1 + p[0] * p[0]);
    });
  }
};

}  // namespace hoptune::poincare::testing
