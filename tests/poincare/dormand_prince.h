#pragma once
/// @file
/// Test support: an adaptive Dormand–Prince RK5(4) integrator with event
/// location, accurate enough (relative and absolute tolerance near 1e-12)
/// that a central-difference Jacobian of a return map built on it is good to
/// about 1e-7. Used only by the validation models of the tests.
///
/// Reference: J. R. Dormand and P. J. Prince, "A family of embedded
/// Runge–Kutta formulae", J. Comput. Appl. Math. 6 (1980) 19–26 (the
/// coefficients as tabulated by Hairer, Nørsett and Wanner, Solving ODEs I,
/// Table 5.2). Step-size control: the standard one of Hairer et al. (II.4),
/// safety factor 0.9, growth limited to [0.2, 5].
///
/// Events: after each accepted step every guard is checked for a sign change
/// in its direction; the crossing time τ ∈ (0, h] is located by the Illinois
/// variant of regula falsi on g(y(t + τ)), where y(t + τ) is a single
/// Dormand–Prince step of length τ from the start of the accepted step (so
/// the event state is as accurate as an accepted step, with no interpolant),
/// until the bracket is a few ulps of t wide. Of several crossings in one
/// step, the earliest accepted one wins; a crossing whose `accept` predicate
/// is false is ignored and integration continues.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hoptune::poincare::testing {

/// Small fixed-capacity vector: no heap allocation in the inner loop.
using State = ::Eigen::Matrix<double, ::Eigen::Dynamic, 1, 0, 8, 1>;
/// dy/dt = f(t, y), written into `dydt`.
using Rhs = std::function<void(double t, const State& y, State& dydt)>;

struct Guard {
  std::string name;
  std::function<double(double t, const State& y)> value;
  int direction = 0;  ///< +1 rising (− to +), −1 falling, 0 either.
  std::function<bool(double t, const State& y)> accept;  ///< Empty: always accept.
};

struct IntegratorOptions {
  double rtol = 1e-12;
  double atol = 1e-12;
  double h_initial = 1e-3;
  double h_max = 0.05;      ///< Caps the step so that no guard can cross twice unseen.
  int max_steps = 2000000;
};

struct EventResult {
  bool ok = false;       ///< A guard fired before t_max.
  std::string failure;   ///< Why not: time limit, step limit, non-finite state.
  int guard = -1;        ///< Index of the guard that fired.
  double t = 0;
  State y;
  int steps = 0;         ///< Accepted steps.
};

/// Integrates from (t0, y0) until a guard fires or t reaches t_max.
EventResult integrateToEvent(const Rhs& f, double t0, const State& y0, double t_max,
                             const std::vector<Guard>& guards,
                             const IntegratorOptions& options = {});

}  // namespace hoptune::poincare::testing
