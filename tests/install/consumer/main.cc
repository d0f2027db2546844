// Uses each installed hoptune library once, through its installed headers
// and its exported target, and checks a known answer; exits non-zero and says
// why on the first wrong one. Built by tests/install/install_consumer_test.cmake.

#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "controller/fsm_controller.h"
#include "controller/fsm_params.h"
#include "optimize/gait_stability.h"
#include "optimize/search/search.h"
#include "poincare/map_pool.h"
#include "poincare/poincare.h"
#include "poincare/return_map.h"
#include "sim/build_info.h"
#include "sim/model_params.h"
#include "sim/simulation.h"

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

// hoptune::controller: a flight sample, then a touchdown with the body pitched
// nose-up past φ_d (td_pos: SWING → HOLD), where Table 2 commands i = 0.
void controllerStep() {
  namespace ctl = hoptune::controller;
  const ctl::FsmParams params;
  ctl::FsmState state = ctl::initialState(params);
  ctl::SensorReading reading;
  reading.t = 0.0;
  reading.z = 0.6;
  reading.q1 = 0.1;
  reading.q2 = -0.8;
  reading.q3 = -0.8;
  ctl::CurrentCommand command = ctl::step(reading, params, state);
  check(state.phase == ctl::Phase::kSwing, "controller: first flight sample stays in SWING");
  check(std::abs(command.i1) <= params.i1_max && std::abs(command.i2) <= params.i2_max,
        "controller: swing command within the current limits");
  reading.t = 0.0005;
  reading.phi = params.phi_d + 0.05;
  reading.foot_switch = true;
  command = ctl::step(reading, params, state);
  check(state.phase == ctl::Phase::kHold && state.last_event == ctl::Event::kTdPos,
        std::string("controller: touchdown nose-up is td_pos into HOLD (got ") +
            ctl::toString(state.phase) + ")");
  check(command.i1 == 0.0 && command.i2 == 0.0, "controller: HOLD commands zero currents");
}

// hoptune::poincare: the affine map P(x) = x* + A (x − x*) has the fixed point
// x* and the Floquet multipliers eig(A) = {0.5, −0.3}.
class AffineMap : public hoptune::poincare::ReturnMap {
 public:
  AffineMap(::Eigen::Matrix2d a, ::Eigen::Vector2d x_star) : a_(std::move(a)), x_star_(std::move(x_star)) {}
  int dimension() const override { return 2; }
  std::vector<std::string> stateNames() const override { return {"u", "v"}; }
  ::Eigen::VectorXd stateScales() const override { return ::Eigen::Vector2d(1.0, 1.0); }
  hoptune::poincare::MapResult apply(const ::Eigen::VectorXd& x) override {
    return hoptune::poincare::MapResult::success(x_star_ + a_ * (x - x_star_), 1.0);
  }

 private:
  ::Eigen::Matrix2d a_;
  ::Eigen::Vector2d x_star_;
};

void floquetOfLinearMap() {
  namespace pc = hoptune::poincare;
  ::Eigen::Matrix2d a;
  a << 0.5, 0.2, 0.0, -0.3;
  const ::Eigen::Vector2d x_star(1.0, -2.0);
  pc::MapPool pool([a, x_star] { return std::make_unique<AffineMap>(a, x_star); });
  const pc::LimitCycleReport report = pc::analyzeLimitCycle(pool, ::Eigen::Vector2d(1.3, -1.5));
  check(report.ok, "poincare: analysis of the affine map succeeds " + report.failure);
  if (!report.ok) return;
  // Central differences of an affine map are exact up to round-off.
  check((report.fixed_point.x - x_star).norm() < 1e-9, "poincare: fixed point is x*");
  const auto& m = report.floquet.multipliers;
  check(m.size() == 2 && std::abs(m[0].value - std::complex<double>(0.5)) < 1e-8 &&
            std::abs(m[1].value - std::complex<double>(-0.3)) < 1e-8,
        "poincare: Floquet multipliers are 0.5 and -0.3");
  check(report.floquet.verdict == pc::Verdict::kStable, "poincare: verdict stable");
}

// hoptune::sim: NDEBUG here agrees with the library (simbody#701, carried by
// the installed hoptune::sim target), and a 0.3 s passive drop runs: the toe
// lands at about 0.14 s.
void passiveDrop() {
  namespace sim = hoptune::sim;
#ifdef NDEBUG
  constexpr bool kNdebugHere = true;
#else
  constexpr bool kNdebugHere = false;
#endif
  check(sim::compiledWithNdebug() == kNdebugHere,
        "sim: NDEBUG of this file agrees with hoptune_sim (simbody#701)");
  sim::KenkenModel model{sim::ModelParams{}};
  sim::RunOptions options;
  options.duration = 0.3;
  options.stop_on_fall = false;
  const sim::RunResult r = sim::runSimulation(model, nullptr, options);
  check(r.summary.end == sim::EndReason::kCompleted, "sim: 0.3 s drop completes " + r.summary.detail);
  check(std::abs(r.summary.duration_simulated - 0.3) < 1e-9 && r.summary.steps > 0,
        "sim: 0.3 s simulated");
}

// hoptune::search (NLopt, Ipopt, SimTK CMA-ES linked privately) on a
// quadratic in the unit box with its minimum at (0.3, 0.7).
void searchQuadratic() {
  namespace search = hoptune::optimize::search;
  search::Problem problem;
  problem.dimension = 2;
  problem.initial = {0.5, 0.5};
  problem.evaluate = [](const std::vector<std::vector<double>>& xs) {
    std::vector<search::Evaluation> out;
    for (const auto& x : xs) {
      search::Evaluation e;
      e.objective = (x[0] - 0.3) * (x[0] - 0.3) + (x[1] - 0.7) * (x[1] - 0.7);
      out.push_back(e);
    }
    return out;
  };
  search::Settings settings;
  settings.algorithm = "bobyqa";
  settings.max_evaluations = 200;
  const search::Result r = search::runSearch(problem, settings);
  // BOBYQA is exact on a quadratic up to its x tolerance (1e-4 by default).
  check(r.best.size() == 2 && std::abs(r.best[0] - 0.3) < 1e-3 && std::abs(r.best[1] - 0.7) < 1e-3,
        "search: bobyqa finds (0.3, 0.7)");
}

void optimizeNames() {
  namespace opt = hoptune::optimize;
  const auto method = opt::parseStabilityMethod("regression");
  check(method && *method == opt::StabilityMethod::kRegression &&
            std::string(opt::toString(*method)) == "regression",
        "optimize: stability method names round-trip");
}

}  // namespace

int main() {
  controllerStep();
  floquetOfLinearMap();
  passiveDrop();
  searchQuadratic();
  optimizeNames();
  std::printf("%s\n", failures == 0 ? "hoptune consumer: all checks passed" : "hoptune consumer: FAILED");
  return failures == 0 ? 0 : 1;
}
