// Convergence of a whole run with the integrator accuracy (tests
// simulation.h's runSimulation with RunOptions::accuracy). The default
// accuracy in studies/models/kenken.yaml cites this test.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/kenken_model.h"
#include "sim/simulation.h"
#include "test_util.h"

namespace hoptune::sim {
namespace {

struct Outcome {
  double z = NAN, phi = NAN;  ///< Hip height [m] and body pitch [rad] at the end.
};

/// The default passive drop (toe 0.1 m above the ground, zero currents) up to
/// 0.3 s: through the first impact (0.14 s) and to the bottom of the stance,
/// where the hip actuator's cap-end chamber has been driven to vapour pressure
/// and back.
Outcome passiveDrop(double accuracy) {
  KenkenModel model{ModelParams{}};
  RunOptions opt;
  opt.duration = 0.3;
  opt.accuracy = accuracy;
  opt.stop_on_fall = false;
  const RunResult r = runSimulation(model, nullptr, opt);
  EXPECT_EQ(r.summary.end, EndReason::kCompleted) << r.summary.detail;
  if (r.samples.empty()) return {};
  EXPECT_NEAR(r.samples.back().t, opt.duration, 1e-12);
  return {r.samples.back().q.z, r.samples.back().q.phi};
}

TEST(ConvergenceTest, PassiveDropConvergesWithAccuracy) {
  // Reference at 1e-8, a hundred times tighter than the tightest run tested.
  const Outcome ref = passiveDrop(1e-8);
  std::vector<double> accuracies = {1e-3, 1e-4, 1e-5, 1e-6};
  std::vector<double> err;
  for (double a : accuracies) {
    const Outcome o = passiveDrop(a);
    // One error for both outputs, metres and radians alike: the hip height
    // is O(0.4 m) and the pitch O(0.2 rad), so neither dominates unfairly.
    err.push_back(std::max(std::abs(o.z - ref.z), std::abs(o.phi - ref.phi)));
    std::printf("accuracy %g: error %.3g\n", a, err.back());
  }
  const double e3 = err[0], e4 = err[1], e6 = err[3];
  // Tightening the tolerance a thousandfold must reduce the error at least
  // tenfold (measured: 2e-5 at 1e-3, 6e-7 at 1e-6). Errors between 1e-4 and
  // 1e-6 are not ranked against each other: all three sit at 1–6e-7, in no
  // fixed order, because they are made in one place, the 5 ms at t = 0.15 s
  // when the hip's rod-end chamber is above the relief pressure (a kink in
  // the relief flow, max(0, P − P_relief), which step-size control resolves
  // only to about this level). The reference is not the limit: against a
  // 1e-10 run it is good to 2e-9, and 1e-7 already gives 2e-8.
  EXPECT_LT(e6, 0.1 * e3) << "error at 1e-3: " << e3 << ", at 1e-6: " << e6;
  EXPECT_LT(e4, 1e-3);
  EXPECT_LT(e6, 1e-5);
}

}  // namespace
}  // namespace hoptune::sim
