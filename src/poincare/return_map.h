#pragma once
/// @file
/// The return map (Poincaré map) of a limit cycle, as an interface that the
/// generic analysis in this folder works on: fixed point, finite-difference
/// Jacobian, Floquet multipliers, decay check and basin estimate.
///
/// A return map P takes a state x on a Poincaré section Σ (for Kenken: the
/// state at the first controller sample after a flight apex), simulates the
/// system from there to the next crossing of Σ and returns the state there,
/// P(x), with the time taken (the stride period). A periodic gait is a fixed
/// point x* = P(x*); its Floquet multipliers are the eigenvalues of ∂P/∂x at
/// x*.
///
/// Contract for implementations (what every map must provide)
/// -----------------------------------------------------------
/// - `dimension()`, `stateNames()` and `stateScales()` are constant for the
///   life of the object and equal for every object the same factory makes.
///   Names are unique and identify the coordinates in reports, in the held
///   and basin options and in JSON (e.g. "z_apex", "xdot", "phi", "phidot").
/// - `stateScales()` gives a typical size of a variation of each coordinate,
///   in its SI unit, positive and finite. The analysis works in the scaled
///   coordinates z_i = x_i / scale_i: finite-difference steps are
///   h_i = ε·scale_i, residuals and distances are measured in z, and the
///   eigenvectors are normalized in z. Choose scales so that a unit change in
///   any z is "equally large" for the gait, e.g. 0.01 m for an apex height,
///   0.1 m/s for a speed, 0.01 rad for a pitch angle, 0.1 rad/s for a rate,
///   1 MPa for a chamber pressure.
/// - `apply(x)` must be a pure function of x: the same x gives the same
///   result, bit for bit, whatever was applied before and on whichever thread.
///   A map that keeps mutable simulation objects (a Simbody System, State,
///   integrator, controller state) must rebuild or reset every one of them
///   from x and from immutable data at each call. Everything of the full
///   system state that is not in x (the coordinates the section fixes, the
///   hydraulic states not in the reduced state, the controller's memory, the
///   phase of the 0.5 ms controller clock at the section) is set by a stated
///   rule, for example taken from a reference orbit or from the section
///   condition, and that rule is documented by the map.
/// - `apply` never throws: a fall, a missed section crossing, a timeout, an
///   integrator failure or a non-finite state is returned as a failed
///   MapResult with a reason. (The pool still catches exceptions, see
///   map_pool.h, so that one bad implementation cannot abort a parallel
///   region, but that is a safety net, not the interface.)
/// - The returned state lies on the section again, in the same coordinates.
///   The period is the time from x to P(x) in seconds.
///
/// `apply` is deliberately not `const`: the object *is* the mutable,
/// per-thread part (as Pinocchio's Data is to its shared Model). The
/// analysis never shares one ReturnMap between threads; it makes one per
/// thread with a MapFactory (map_pool.h). The factory captures only
/// immutable data (model and controller parameters, the reference orbit)
/// by value, and each map builds its own Simbody system from it.
///
/// Implementations
/// ---------------
/// Kenken's apex-to-apex stride map is src/optimize/kenken_return_map.h, over
/// src/sim/stride_map.h, which documents its section, the phase of the
/// controller clock there and the coordinates it carries. The validation
/// maps (rimless wheel, simplest walker, SLIP) are in
/// tests/poincare/validation_models.h. For any simulated map:
/// - finite differences need a tight integrator accuracy and steps well
///   above its noise (jacobian.h): pick the scales so that ε·scale_i lands in
///   that window;
/// - states that are fast and strongly damped may be set by a rule instead
///   of carried; carried, their multipliers are near 0;
/// - a multiplier near 1 of a gait whose energy the controller does not
///   regulate is information about the controller: declare it neutral
///   (floquet.h) only if the model really conserves that quantity.

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hoptune::poincare {

/// Outcome of one application of a return map.
struct MapResult {
  bool ok = false;             ///< True when the next section crossing was reached.
  std::string failure;         ///< Why not, when !ok (empty when ok).
  ::Eigen::VectorXd next;      ///< P(x), valid when ok.
  double period = std::numeric_limits<double>::quiet_NaN();  ///< Return time [s], valid when ok.

  static MapResult success(::Eigen::VectorXd next, double period);
  static MapResult failed(std::string reason);
};

/// A return map of a hybrid or smooth dynamical system on a Poincaré section.
class ReturnMap {
 public:
  virtual ~ReturnMap() = default;
  /// Number of coordinates of the section state.
  virtual int dimension() const = 0;
  /// One unique name per coordinate.
  virtual std::vector<std::string> stateNames() const = 0;
  /// Typical variation of each coordinate [SI unit of that coordinate], > 0.
  virtual ::Eigen::VectorXd stateScales() const = 0;
  /// Simulates from x on the section to the next crossing. Never throws.
  virtual MapResult apply(const ::Eigen::VectorXd& x) = 0;
};

/// Makes a fresh, independent map; called once per thread.
using MapFactory = std::function<std::unique_ptr<ReturnMap>()>;

/// Applies the map and enforces the contract on the result: a non-finite or
/// wrongly sized input, an exception, a wrongly sized or non-finite output or
/// a non-finite period all become failed results with a reason.
MapResult guardedApply(ReturnMap& map, const ::Eigen::VectorXd& x);

/// A sequence of iterates x_0, x_1 = P(x_0), ... of one map.
struct Orbit {
  std::vector<::Eigen::VectorXd> states;  ///< x_0 … x_k (x_0 is the start).
  std::vector<double> periods;            ///< Period of stride j (x_j → x_{j+1}) [s].
  bool ok = true;                         ///< False if a stride failed.
  std::string failure;                    ///< Reason of the failed stride.
  int failed_stride = -1;                 ///< Index j of the stride that failed, or −1.
  int strides() const { return static_cast<int>(periods.size()); }
};

/// Called after each stride with (stride count k, x_k); returning true stops.
using OrbitStop = std::function<bool(int, const ::Eigen::VectorXd&)>;

/// Iterates the map up to `strides` times from x0, stopping at the first
/// failure or when `stop` (optional) returns true.
Orbit iterateMap(ReturnMap& map, const ::Eigen::VectorXd& x0, int strides,
                 const OrbitStop& stop = {});

}  // namespace hoptune::poincare
