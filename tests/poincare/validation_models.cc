#include "validation_models.h"

#include <cmath>
#include <sstream>

namespace hoptune::poincare::testing {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string failureAt(const std::string& what, const EventResult& e) {
  std::ostringstream msg;
  msg << what << " (t = " << e.t << ")";
  if (!e.failure.empty()) msg << ": " << e.failure;
  return msg.str();
}

}  // namespace

// --- rimless wheel ---------------------------------------------------------

double rimlessWheelFixedPoint(const RimlessWheelParams& p) {
  const double c = std::cos(2 * p.alpha);
  return c * std::sqrt(4 * p.gravity / p.leg_length * std::sin(p.alpha) * std::sin(p.slope) /
                       (1 - c * c));
}

double rimlessWheelMultiplier(const RimlessWheelParams& p) {
  const double c = std::cos(2 * p.alpha);
  return c * c;
}

MapResult RimlessWheelMap::apply(const ::Eigen::VectorXd& x) {
  const double omega = x[0];
  if (!(omega > 0)) return MapResult::failed("not rolling downhill (thetadot <= 0)");
  const double w2 = p_.gravity / p_.leg_length;
  const Rhs f = [w2](double, const State& y, State& dy) {
    dy.resize(2);
    dy[0] = y[1];
    dy[1] = w2 * std::sin(y[0]);  // inverted pendulum about the stance spoke's foot
  };
  const double theta_strike = p_.slope + p_.alpha;
  const std::vector<Guard> guards{
      // heelstrike: θ − (γ + α) crosses zero rising → next spoke in contact
      {"heelstrike", [theta_strike](double, const State& y) { return y[0] - theta_strike; }, +1, {}},
      // roll-back: θ̇ falls through zero → the wheel did not pass the vertical
      {"rollback", [](double, const State& y) { return y[1]; }, -1, {}}};
  State y0(2);
  y0 << p_.slope - p_.alpha, omega;
  const EventResult e = integrateToEvent(f, 0.0, y0, 20.0, guards);
  if (!e.ok) return MapResult::failed(failureAt("no heelstrike", e));
  if (e.guard == 1) return MapResult::failed(failureAt("rolled back before the next spoke", e));
  ::Eigen::VectorXd next(1);
  next[0] = std::cos(2 * p_.alpha) * e.y[1];  // θ̇ ⇐ θ̇ cos(2α)
  return MapResult::success(next, e.t);
}

// --- simplest walker --------------------------------------------------------

MapResult SimplestWalkerMap::apply(const ::Eigen::VectorXd& x) {
  last_scuffs_ = 0;
  const double gamma = p_.slope;
  const double theta = x[0], thetadot = x[1];
  const Rhs f = [gamma](double, const State& y, State& dy) {
    dy.resize(4);
    const double thdd = std::sin(y[0] - gamma);  // eq. (3), first line
    dy[0] = y[1];
    dy[1] = thdd;
    dy[2] = y[3];
    // eq. (3), second line
    dy[3] = thdd + y[1] * y[1] * std::sin(y[2]) - std::cos(y[0] - gamma) * std::sin(y[2]);
  };
  int* scuffs = &last_scuffs_;
  const std::vector<Guard> guards{
      // heelstrike: φ − 2θ crosses zero from below with θ < 0
      {"heelstrike", [](double, const State& y) { return y[2] - 2 * y[0]; }, +1,
       [](double, const State& y) { return y[0] < 0; }},
      // scuffing: φ − 2θ crosses zero from above (mid-stance); ignored, counted
      {"scuff", [](double, const State& y) { return y[2] - 2 * y[0]; }, -1,
       [scuffs](double, const State&) {
         ++*scuffs;
         return false;
       }},
      // fall: the stance leg passes the horizontal, cos(θ − γ) falls through zero
      {"fall", [gamma](double, const State& y) { return std::cos(y[0] - gamma); }, -1, {}}};
  State y0(4);
  y0 << theta, thetadot, 2 * theta, (1 - std::cos(2 * theta)) * thetadot;
  const EventResult e = integrateToEvent(f, 0.0, y0, 40.0, guards);
  if (!e.ok) return MapResult::failed(failureAt("no heelstrike", e));
  if (e.guard == 2) return MapResult::failed(failureAt("fell", e));
  const double th = e.y[0], thd = e.y[1];
  const double c = std::cos(2 * th);
  ::Eigen::VectorXd next(2);
  next << -th, c * thd;  // eq. (4): θ⁺ = −θ⁻, θ̇⁺ = cos 2θ⁻ θ̇⁻
  return MapResult::success(next, e.t);
}

// --- SLIP -----------------------------------------------------------------

double SlipMap::specificEnergy(const ::Eigen::VectorXd& x) const {
  return 0.5 * x[1] * x[1] + p_.gravity * x[0];
}

MapResult SlipMap::apply(const ::Eigen::VectorXd& x) {
  const double g = p_.gravity, L0 = p_.rest_length, beta = p_.touchdown_angle;
  const double y_apex = x[0], xdot = x[1];
  const double y_td = L0 * std::cos(beta);
  if (!(y_apex > y_td)) return MapResult::failed("apex below touchdown height");
  // Flight down to touchdown: ballistic, closed form.
  const double t_down = std::sqrt(2 * (y_apex - y_td) / g);
  const double vy_td = -g * t_down;
  // Stance: foot at the origin, state (p_x, p_y, v_x, v_y) of the mass.
  const double k_m = p_.stiffness / p_.mass;
  const Rhs f = [k_m, L0, g](double, const State& s, State& ds) {
    ds.resize(4);
    const double r = std::hypot(s[0], s[1]);
    const double a = k_m * (L0 - r) / r;  // spring force along the leg, per unit mass
    ds[0] = s[2];
    ds[1] = s[3];
    ds[2] = a * s[0];
    ds[3] = a * s[1] - g;
  };
  const std::vector<Guard> guards{
      // lift-off: leg length r − L0 crosses zero rising → spring back at rest length
      {"liftoff", [L0](double, const State& s) { return std::hypot(s[0], s[1]) - L0; }, +1, {}},
      // collapse: the mass reaches the ground, p_y falls through zero
      {"collapse", [](double, const State& s) { return s[1]; }, -1, {}}};
  State s0(4);
  s0 << -L0 * std::sin(beta), y_td, xdot, vy_td;
  const EventResult e = integrateToEvent(f, 0.0, s0, 10.0, guards);
  if (!e.ok) return MapResult::failed(failureAt("no lift-off", e));
  if (e.guard == 1) return MapResult::failed(failureAt("leg collapsed", e));
  const double vx = e.y[2], vy = e.y[3];
  if (!(vy > 0)) return MapResult::failed("lift-off with a downward velocity: no apex");
  // Flight up to the apex, closed form.
  const double t_up = vy / g;
  ::Eigen::VectorXd next(2);
  next << e.y[1] + vy * vy / (2 * g), vx;
  return MapResult::success(next, t_down + e.t + t_up);
}

}  // namespace hoptune::poincare::testing
