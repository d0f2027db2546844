// Tests of search.h on problems with known optima (a shifted sphere,
// Rosenbrock, HS071 with its equality relaxed), of the budget, of
// determinism (two runs; CMA-ES batches evaluated serially and with OpenMP),
// of failed and throwing evaluators, and of the finite-difference gradient
// that the Ipopt refinement uses. Every tolerance says where it comes from.
#include "optimize/search/search.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "optimize/search/finite_difference.h"

namespace hoptune::optimize::search {
namespace {

using Point = std::vector<double>;
using PointFunction = std::function<Evaluation(const Point&)>;

/// A batch evaluator that applies `f` to each candidate in order.
BatchEvaluator serial(PointFunction f) {
  return [f](const std::vector<Point>& batch) {
    std::vector<Evaluation> out;
    out.reserve(batch.size());
    for (const Point& u : batch) out.push_back(f(u));
    return out;
  };
}

/// The same with an OpenMP loop (4 threads even on 2 cores, dynamic
/// schedule: the completion order varies from run to run).
BatchEvaluator parallel(PointFunction f) {
  return [f](const std::vector<Point>& batch) {
    std::vector<Evaluation> out(batch.size());
    const int count = static_cast<int>(batch.size());
#pragma omp parallel for num_threads(4) schedule(dynamic, 1)
    for (int i = 0; i < count; ++i) out[i] = f(batch[i]);
    return out;
  };
}

// Shifted sphere f(u) = Σ (u_i − c_i)², minimum 0 at c (not at the box centre
// or a third, which DIRECT samples first).
const Point kSphereCentre = {0.3, 0.7, 0.45};

Evaluation sphere(const Point& u) {
  Evaluation e;
  for (std::size_t i = 0; i < u.size(); ++i) e.objective += std::pow(u[i] - kSphereCentre[i], 2);
  return e;
}

Problem sphereProblem() {
  Problem p;
  p.dimension = 3;
  p.initial = {0.8, 0.2, 0.9};
  p.evaluate = serial(sphere);
  return p;
}

// Rosenbrock on x = −2 + 4u ∈ [−2, 2]²: minimum 0 at x = (1, 1), u = (0.75, 0.75).
Evaluation rosenbrock(const Point& u) {
  const double x = -2 + 4 * u[0];
  const double y = -2 + 4 * u[1];
  Evaluation e;
  e.objective = 100 * std::pow(y - x * x, 2) + std::pow(1 - x, 2);
  return e;
}

Problem rosenbrockProblem() {
  Problem p;
  p.dimension = 2;
  p.initial = {0.2, 0.8};  // x = (−1.2, 1.2), the classical start is (−1.2, 1)
  p.evaluate = serial(rosenbrock);
  return p;
}

// HS071 (Hock & Schittkowski problem 71, Ipopt's example) on x = 1 + 4u ∈
// [1, 5]^4: min x1 x4 (x1 + x2 + x3) + x3 s.t. x1 x2 x3 x4 >= 25 and
// Σ x_i² = 40. Our interface has inequalities only; the equality is relaxed to
// Σ x_i² <= 40, which is the side active at the optimum (Ipopt's multiplier
// for it is positive), so the optimum stays f* = 17.0140173 at
// x* = (1, 4.7429994, 3.8211503, 1.3794082). Constraints scaled to O(1).
constexpr double kHs071Optimum = 17.0140173;
const Point kHs071X = {1.0, 4.7429994, 3.8211503, 1.3794082};

Evaluation hs071(const Point& u) {
  double x[4];
  for (int i = 0; i < 4; ++i) x[i] = 1 + 4 * u[i];
  Evaluation e;
  e.objective = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  e.constraints = {(25 - x[0] * x[1] * x[2] * x[3]) / 25,
                   (x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 40) / 40};
  return e;
}

Problem hs071Problem() {
  Problem p;
  p.dimension = 4;
  p.num_constraints = 2;
  p.initial = {0.0, 0.75, 0.75, 0.0};  // x = (1, 4, 4, 1), Ipopt's start (1, 5, 5, 1) moved inside
  p.evaluate = serial(hs071);
  return p;
}

/// Every batch a run evaluated, as the observer saw it.
struct Recorder {
  std::vector<std::vector<Point>> candidates;
  std::vector<std::vector<Evaluation>> results;
  BatchObserver observer() {
    return [this](const std::vector<Point>& c, const std::vector<Evaluation>& r) {
      candidates.push_back(c);
      results.push_back(r);
    };
  }
  int total() const {
    int n = 0;
    for (const auto& b : candidates) n += static_cast<int>(b.size());
    return n;
  }
};

Settings settingsFor(const std::string& algorithm, int budget) {
  Settings s;
  s.algorithm = algorithm;
  s.max_evaluations = budget;
  s.seed = 20240611;
  return s;
}

double distance(const Point& a, const Point& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

void expectIdentical(const Result& a, const Result& b) {
  EXPECT_EQ(a.best, b.best);
  // Bitwise: EXPECT_EQ on doubles compares exactly.
  EXPECT_EQ(a.best_objective, b.best_objective);
  EXPECT_EQ(a.best_constraints, b.best_constraints);
  EXPECT_EQ(a.feasible, b.feasible);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.batches, b.batches);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
}

void expectSameBatches(const Recorder& a, const Recorder& b) {
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (std::size_t k = 0; k < a.candidates.size(); ++k) {
    ASSERT_EQ(a.candidates[k], b.candidates[k]) << "batch " << k;
    ASSERT_EQ(a.results[k].size(), b.results[k].size());
    for (std::size_t i = 0; i < a.results[k].size(); ++i) {
      ASSERT_EQ(a.results[k][i].objective, b.results[k][i].objective);
    }
  }
}

const std::vector<std::string> kAll = {"bobyqa", "neldermead", "sbplx", "cobyla", "crs2",
                                       "direct_l", "isres", "esch", "cmaes", "ipopt"};

// --- The catalogue and argument checks ---------------------------------------

TEST(SearchTest, ListsEveryAlgorithmWithADescription) {
  std::vector<std::string> names;
  for (const auto& info : supportedAlgorithms()) {
    names.push_back(info.name);
    EXPECT_FALSE(info.description.empty()) << info.name;
  }
  EXPECT_EQ(names, kAll);
}

TEST(SearchTest, RejectsInvalidProblemsAndSettings) {
  const Problem good = sphereProblem();
  EXPECT_THROW(runSearch(good, settingsFor("simplex", 10)), std::invalid_argument);
  EXPECT_THROW(runSearch(good, settingsFor("bobyqa", 0)), std::invalid_argument);
  Problem outside = good;
  outside.initial[1] = 1.5;
  EXPECT_THROW(runSearch(outside, settingsFor("bobyqa", 10)), std::invalid_argument);
  Problem short_initial = good;
  short_initial.initial.pop_back();
  EXPECT_THROW(runSearch(short_initial, settingsFor("bobyqa", 10)), std::invalid_argument);
  Problem no_evaluator = good;
  no_evaluator.evaluate = nullptr;
  EXPECT_THROW(runSearch(no_evaluator, settingsFor("bobyqa", 10)), std::invalid_argument);
  Problem one_d = good;
  one_d.dimension = 1;
  one_d.initial = {0.5};
  EXPECT_THROW(runSearch(one_d, settingsFor("cmaes", 100)), std::invalid_argument);
  // Fewer evaluations than one CMA-ES generation (default λ = 7 for n = 3).
  EXPECT_THROW(runSearch(good, settingsFor("cmaes", 6)), std::invalid_argument);
}

TEST(SearchTest, RejectsAnEvaluatorThatBreaksItsContract) {
  Problem nan = sphereProblem();
  nan.evaluate = serial([](const Point&) {
    Evaluation e;
    e.objective = std::nan("");
    return e;
  });
  EXPECT_THROW(runSearch(nan, settingsFor("neldermead", 50)), std::runtime_error);
  Problem wrong_count = sphereProblem();
  wrong_count.evaluate = [](const std::vector<Point>&) { return std::vector<Evaluation>{}; };
  EXPECT_THROW(runSearch(wrong_count, settingsFor("cmaes", 50)), std::runtime_error);
  Problem missing_constraint = hs071Problem();
  // No constraint values for a problem that has two. (Not sphere(): it
  // reads kSphereCentre, of dimension 3, at each of HS071's 4 coordinates,
  // which ASan found reading past its end.)
  missing_constraint.evaluate = serial([](const Point&) { return Evaluation{}; });
  EXPECT_THROW(runSearch(missing_constraint, settingsFor("ipopt", 50)), std::runtime_error);
}

// --- Known optima --------------------------------------------------------------

/// The check for one algorithm on one problem.
struct Case {
  std::string algorithm;
  int budget;
  /// Largest accepted |u − u*|∞ (sphere, Rosenbrock) or |f − f*| (HS071).
  double tolerance;
};

std::string caseName(const ::testing::TestParamInfo<Case>& info) { return info.param.algorithm; }

class SphereTest : public ::testing::TestWithParam<Case> {};

TEST_P(SphereTest, FindsTheShiftedCentre) {
  const Case& c = GetParam();
  Recorder recorder;
  const Result r =
      runSearch(sphereProblem(), settingsFor(c.algorithm, c.budget), recorder.observer());
  EXPECT_LE(distance(r.best, kSphereCentre), c.tolerance) << r.stop_reason;
  EXPECT_TRUE(r.feasible);
  EXPECT_LE(r.evaluations, c.budget);
  EXPECT_EQ(r.evaluations, recorder.total());
  EXPECT_EQ(r.batches, static_cast<int>(recorder.candidates.size()));
  EXPECT_EQ(r.best_objective, sphere(r.best).objective);
}

// Tolerances. The converging methods stop on x_tolerance = 1e-4 (a step or
// simplex size, not the distance to the optimum; measured distances 0 to
// 6e-5), so 1e-3 is 10× that step. DIRECT-L has no such stop and uses the
// whole budget (measured 1e-11); Ipopt converges quadratically near a
// quadratic minimum (measured 6e-11). ISRES and ESCH barely adapt their
// steps: with this seed they reach 9e-3 and 4e-3 after 2000 evaluations, so
// 2e-2, 25× closer than the start (0.5 away), still catches a lost best point
// or a wrong box.
INSTANTIATE_TEST_SUITE_P(
    AllAlgorithms, SphereTest,
    ::testing::Values(Case{"bobyqa", 2000, 1e-3}, Case{"neldermead", 2000, 1e-3},
                      Case{"sbplx", 2000, 1e-3}, Case{"cobyla", 2000, 1e-3},
                      Case{"crs2", 2000, 1e-3}, Case{"direct_l", 2000, 1e-6},
                      Case{"isres", 2000, 2e-2}, Case{"esch", 2000, 2e-2},
                      Case{"cmaes", 2000, 1e-3}, Case{"ipopt", 2000, 1e-6}),
    caseName);

class RosenbrockTest : public ::testing::TestWithParam<Case> {};

TEST_P(RosenbrockTest, FollowsTheValleyToTheMinimum) {
  const Case& c = GetParam();
  const Result r = runSearch(rosenbrockProblem(), settingsFor(c.algorithm, c.budget));
  EXPECT_LE(distance(r.best, {0.75, 0.75}), c.tolerance) << r.stop_reason;
  // f ≈ 100·|Δx|² near the minimum: 1e-6 is |Δu| ≈ 2.5e-5 along the steep
  // direction; the runs measured 1e-8 to 4e-8.
  EXPECT_LE(r.best_objective, 1e-6) << r.stop_reason;
  EXPECT_LE(r.evaluations, c.budget);
}

// The valley floor is flat: stopping at x_tolerance = 1e-4 left the local
// methods and CMA-ES 1.4e-5 to 1e-4 from (0.75, 0.75); 1e-3 is 10× that
// step. Ipopt's central differences (h = 1e-4) have an error h²·|f'''|/6 of
// about 1e-4 here, where x = 4u makes the valley steep in u; the stationary
// point moves by H⁻¹ times that along the flat valley: measured 1.6e-5, so
// 1e-4. COBYLA's linear models crawl along the curved valley (XTOL after 1300
// evaluations, 0.09 away) and are tested on the sphere and HS071 instead; the
// global methods belong to the sphere test.
INSTANTIATE_TEST_SUITE_P(LocalAlgorithms, RosenbrockTest,
                         ::testing::Values(Case{"bobyqa", 2000, 1e-3},
                                           Case{"neldermead", 2000, 1e-3},
                                           Case{"sbplx", 2000, 1e-3}, Case{"cmaes", 2000, 1e-3},
                                           Case{"ipopt", 2000, 1e-4}),
                         caseName);

class Hs071Test : public ::testing::TestWithParam<Case> {};

TEST_P(Hs071Test, ReachesTheKnownOptimumFeasibly) {
  const Case& c = GetParam();
  Settings s = settingsFor(c.algorithm, c.budget);
  s.ipopt.fd_step = 1e-5;
  const Result r = runSearch(hs071Problem(), s);
  EXPECT_NEAR(r.best_objective, kHs071Optimum, c.tolerance) << r.stop_reason;
  // Feasible within the default constraint_tolerance (1e-6 on the scaled g).
  EXPECT_TRUE(r.feasible);
  for (double g : r.best_constraints) EXPECT_LE(g, s.constraint_tolerance);
  EXPECT_LE(r.evaluations, c.budget);
  Point x(4);
  for (int i = 0; i < 4; ++i) x[i] = 1 + 4 * r.best[i];
  // x* itself: a bound (x1 = 1) and two active constraints pin it, so the
  // error in x is of the order of the error in f divided by the multipliers
  // (0.55 and 0.16, Ipopt's HS071 output): 0.1 for ISRES, 1e-3 otherwise.
  EXPECT_LE(distance(x, kHs071X), c.algorithm == "isres" ? 0.1 : 1e-3);
}

// f* = 17.0140173 is quoted to 8 digits (±5e-8). Ipopt with central
// differences (h = 1e-5, gradient error ~1e-9) and tol 1e-6 measured
// |f − f*| = 1e-8: 1e-6 leaves 100×. COBYLA stops at xtol 1e-4 and measured
// 1.1e-5: 1e-4. ISRES is a stochastic-ranking evolution strategy whose
// convergence test seldom bites: after 20000 evaluations this seed measured
// 9.7e-4, so 5e-3 (0.03 % of f*).
INSTANTIATE_TEST_SUITE_P(ConstrainedAlgorithms, Hs071Test,
                         ::testing::Values(Case{"cobyla", 2000, 1e-4},
                                           Case{"isres", 20000, 5e-3},
                                           Case{"ipopt", 2000, 1e-6}),
                         caseName);

TEST(Hs071Test, IpoptWithForwardDifferencesAlsoConverges) {
  Settings s = settingsFor("ipopt", 2000);
  s.ipopt.central_differences = false;
  const Result r = runSearch(hs071Problem(), s);
  // Forward differences at h = 1e-4 (gradient error O(h) ≈ 1e-4) measured
  // |f − f*| = 1e-8 here too: the bound and the two active constraints pin
  // x*. 1e-5 allows for that gradient error times the multipliers.
  EXPECT_NEAR(r.best_objective, kHs071Optimum, 1e-5) << r.stop_reason;
  EXPECT_TRUE(r.feasible);
  // Each gradient costs n = 4 evaluations, the central one 8: measured 50
  // evaluations against 85 with central differences.
  EXPECT_LT(r.evaluations, 85);
}

TEST(PenaltyTest, UnconstrainedMethodsMinimizeTheQuadraticPenalty) {
  // f = (u0 − 0.3)² + (u1 − 0.5)², g = 0.5 − u0 <= 0, w = 1: the penalized
  // objective (u0 − 0.3)² + (0.5 − u0)² + (u1 − 0.5)² is least at (0.4, 0.5),
  // where the methods should end. Result::best is the best feasible point
  // instead, so look at the last batch.
  Problem p;
  p.dimension = 2;
  p.num_constraints = 1;
  p.initial = {0.9, 0.9};
  p.evaluate = serial([](const Point& u) {
    Evaluation e;
    e.objective = std::pow(u[0] - 0.3, 2) + std::pow(u[1] - 0.5, 2);
    e.constraints = {0.5 - u[0]};
    return e;
  });
  for (const std::string a : {"bobyqa", "neldermead", "cmaes"}) {
    Settings s = settingsFor(a, 2000);
    s.penalty_weight = 1;
    Recorder recorder;
    const Result r = runSearch(p, s, recorder.observer());
    // The last points lie within the final step (x_tolerance = 1e-4, or
    // CMA-ES's σ when TolX/TolFun stop it) of the penalized optimum: 1e-3 as
    // in the sphere test.
    for (const Point& u : recorder.candidates.back()) {
      EXPECT_NEAR(u[0], 0.4, 1e-3) << a;
      EXPECT_NEAR(u[1], 0.5, 1e-3) << a;
    }
    // The reported best is feasible (u0 >= 0.5, up to the tolerance).
    EXPECT_TRUE(r.feasible) << a;
    EXPECT_GE(r.best[0], 0.5 - s.constraint_tolerance) << a;
  }
}

// --- Budget ---------------------------------------------------------------------

class BudgetTest : public ::testing::TestWithParam<std::string> {};

TEST_P(BudgetTest, IsCountedExactlyAndNeverExceeded) {
  // Rosenbrock with the convergence tests off: every method would go on.
  const std::string& a = GetParam();
  Settings s = settingsFor(a, 37);
  s.x_tolerance = 0;
  s.f_tolerance = 0;
  int evaluated = 0;
  Problem p = rosenbrockProblem();
  const BatchEvaluator inner = p.evaluate;
  p.evaluate = [&](const std::vector<Point>& batch) {
    evaluated += static_cast<int>(batch.size());
    return inner(batch);
  };
  const Result r = runSearch(p, s);
  EXPECT_EQ(r.evaluations, evaluated);
  EXPECT_TRUE(r.budget_exhausted) << r.stop_reason;
  if (a == "cmaes") {
    // Whole generations of λ = 4 + floor(3 ln 2) = 6: floor(37/6)·6.
    EXPECT_EQ(evaluated, 36);
  } else if (a == "ipopt") {
    // Stops when the rest cannot pay for a trial point plus a central
    // gradient with its base point (1 + 2n + 1 = 6).
    EXPECT_LE(evaluated, 37);
    EXPECT_GT(evaluated, 37 - 6);
  } else {
    // NLopt evaluates one point at a time and uses all of it.
    EXPECT_EQ(evaluated, 37);
  }
}

INSTANTIATE_TEST_SUITE_P(AllAlgorithms, BudgetTest, ::testing::ValuesIn(kAll));

// --- Determinism ---------------------------------------------------------------

class DeterminismTest : public ::testing::TestWithParam<std::string> {};

TEST_P(DeterminismTest, TwoRunsGiveIdenticalBatchesAndResults) {
  // HS071: constraints passed natively or through the penalty.
  const Settings s = settingsFor(GetParam(), 300);
  Recorder first, second;
  const Result a = runSearch(hs071Problem(), s, first.observer());
  const Result b = runSearch(hs071Problem(), s, second.observer());
  expectIdentical(a, b);
  expectSameBatches(first, second);
}

INSTANTIATE_TEST_SUITE_P(AllAlgorithms, DeterminismTest, ::testing::ValuesIn(kAll));

TEST(SeedTest, TheSeedDrivesTheStochasticMethods) {
  for (const std::string a : {"crs2", "isres", "esch", "cmaes"}) {
    Settings s = settingsFor(a, 200);
    Recorder one, other;
    runSearch(sphereProblem(), s, one.observer());
    s.seed += 1;
    runSearch(sphereProblem(), s, other.observer());
    EXPECT_NE(one.candidates, other.candidates) << a;
  }
}

TEST(SeedTest, ConcurrentRunsInTwoThreadsMatchASerialRun) {
  // NLopt keeps its random state per thread (thread-local), and each CMA-ES
  // run owns its c-cmaes state, so studies may run side by side.
  for (const std::string a : {"crs2", "isres", "cmaes"}) {
    const Settings s = settingsFor(a, 500);
    const Result reference = runSearch(hs071Problem(), s);
    Result one, other;
    std::thread t1([&] { one = runSearch(hs071Problem(), s); });
    std::thread t2([&] { other = runSearch(hs071Problem(), s); });
    t1.join();
    t2.join();
    expectIdentical(one, reference);
    expectIdentical(other, reference);
  }
}

TEST(CmaesTest, OneBatchPerGenerationSameSerialAndParallel) {
  Settings s = settingsFor("cmaes", 700);
  s.population = 10;
  Problem parallel_problem = hs071Problem();
  parallel_problem.evaluate = parallel(hs071);
  const std::thread::id caller = std::this_thread::get_id();
  bool on_caller_thread = true;
  Recorder serial_run, parallel_run;
  auto observe = [&](Recorder& recorder) -> BatchObserver {
    return [&](const std::vector<Point>& c, const std::vector<Evaluation>& r) {
      on_caller_thread = on_caller_thread && std::this_thread::get_id() == caller;
      recorder.candidates.push_back(c);
      recorder.results.push_back(r);
    };
  };
  const Result a = runSearch(hs071Problem(), s, observe(serial_run));
  const Result b = runSearch(parallel_problem, s, observe(parallel_run));
  expectIdentical(a, b);
  expectSameBatches(serial_run, parallel_run);
  // The evaluator and the observer run on the caller's thread, not SimTK's.
  EXPECT_TRUE(on_caller_thread);
  for (const auto& batch : serial_run.candidates) EXPECT_EQ(batch.size(), 10u);
  EXPECT_EQ(a.evaluations, 700);
  EXPECT_EQ(a.batches, 70);
}

TEST(CmaesTest, LeavesNoParameterFileInTheWorkingDirectory) {
  // c-cmaes writes actparcmaes.par into the working directory; the run
  // removes it when it was not there before.
  std::remove("actparcmaes.par");
  runSearch(sphereProblem(), settingsFor("cmaes", 70));
  std::FILE* left = std::fopen("actparcmaes.par", "r");
  EXPECT_EQ(left, nullptr);
  if (left) std::fclose(left);
}

// --- Failing and throwing evaluators -------------------------------------------

class FailureTest : public ::testing::TestWithParam<std::string> {};

TEST_P(FailureTest, FailedCandidatesArePenalizedNotFatal) {
  // The "simulation" fails on stripes covering 30 % of the u1 axis (period
  // 1/37.7, aligned with no step the methods take) and returns a penalty of
  // 10, above every value of the sphere in the box (< 3).
  Problem p = sphereProblem();
  auto fails = [](const Point& u) { return std::fmod(u[1] * 37.7, 1.0) < 0.3; };
  p.evaluate = serial([&](const Point& u) {
    if (fails(u)) {
      Evaluation e;
      e.objective = 10;
      e.failed = true;
      return e;
    }
    return sphere(u);
  });
  ASSERT_FALSE(fails(p.initial));
  const Result r = runSearch(p, settingsFor(GetParam(), 300));
  EXPECT_GT(r.failed_evaluations, 0);
  EXPECT_FALSE(fails(r.best));
  // Better than the start (f = 0.7025).
  EXPECT_LT(r.best_objective, sphere(p.initial).objective);
}

INSTANTIATE_TEST_SUITE_P(AllAlgorithms, FailureTest, ::testing::ValuesIn(kAll));

class ThrowingEvaluatorTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ThrowingEvaluatorTest, TheEvaluatorsExceptionPropagates) {
  Problem p = hs071Problem();
  int calls = 0;
  p.evaluate = [&](const std::vector<Point>& batch) {
    if (++calls == 5) throw std::runtime_error("simulator exploded");
    return serial(hs071)(batch);
  };
  try {
    runSearch(p, settingsFor(GetParam(), 500));
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "simulator exploded");
  }
  // Nothing is evaluated after the exception.
  EXPECT_EQ(calls, 5);
}

INSTANTIATE_TEST_SUITE_P(AllAlgorithms, ThrowingEvaluatorTest, ::testing::ValuesIn(kAll));

// --- Ipopt's finite differences and mutex --------------------------------------

TEST(FiniteDifferenceTest, MatchesTheAnalyticGradientInsideAndAtTheBounds) {
  // f = sin(3u0) + u0·u1 + exp(u2), g = (u0², u1·u2). On [0,1]³ the second
  // derivatives are at most 9 and the third at most 27 (both from sin 3u0).
  auto f = [](const Point& u) {
    Evaluation e;
    e.objective = std::sin(3 * u[0]) + u[0] * u[1] + std::exp(u[2]);
    e.constraints = {u[0] * u[0], u[1] * u[2]};
    return e;
  };
  auto gradient = [](const Point& u) {
    return Point{3 * std::cos(3 * u[0]) + u[1], u[0], std::exp(u[2])};
  };
  auto jacobian = [](const Point& u) { return Point{2 * u[0], 0, 0, 0, u[2], u[1]}; };
  struct Scheme {
    bool central;
    double step;
    double tolerance;  // inside the box
    double tolerance_at_bounds;
  };
  // Forward, h = 1e-6: truncation h·max|f''|/2 = 4.5e-6, rounding ~ε/h = 2e-10:
  // 1e-5 everywhere. Central, h = 1e-4: truncation h²·max|f'''|/6 = 4.5e-8,
  // rounding ~ε/h = 2e-12: 1e-7; at a bound it falls back to a one-sided
  // difference with h = 1e-4: h·9/2 = 4.5e-4: 5e-4.
  const Scheme schemes[] = {{false, 1e-6, 1e-5, 1e-5}, {true, 1e-4, 1e-7, 5e-4}};
  const Point inside = {0.3, 0.6, 0.45};
  for (const Scheme& scheme : schemes) {
    const FiniteDifference fd(3, scheme.step, scheme.central);
    for (const Point& u : {inside, Point{0.0, 1.0, 0.5}, Point{1.0, 0.0, 1.0}}) {
      const double tol = u == inside ? scheme.tolerance : scheme.tolerance_at_bounds;
      const std::vector<Point> stencil = fd.stencil(u);
      EXPECT_EQ(static_cast<int>(stencil.size()), fd.stencilSize(u));
      for (const Point& x : stencil) {
        for (double v : x) {
          EXPECT_GE(v, 0.0);
          EXPECT_LE(v, 1.0);
        }
      }
      std::vector<Evaluation> values;
      for (const Point& x : stencil) values.push_back(f(x));
      Point g, J;
      fd.assemble(u, f(u), values, g, J);
      const Point g_exact = gradient(u);
      const Point J_exact = jacobian(u);
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(g[j], g_exact[j], tol) << "df/du" << j;
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(J[k], J_exact[k], tol) << "J entry " << k;
    }
  }
  EXPECT_EQ(FiniteDifference(3, 1e-4, false).stencilSize({0.5, 0.5, 0.5}), 3);
  EXPECT_EQ(FiniteDifference(3, 1e-4, true).stencilSize({0.5, 0.5, 0.5}), 6);
  EXPECT_EQ(FiniteDifference(3, 1e-4, true).stencilSize({0.0, 0.5, 1.0}), 4);
}

TEST(IpoptTest, EachGradientIsOneBatch) {
  Recorder recorder;
  runSearch(sphereProblem(), settingsFor("ipopt", 2000), recorder.observer());
  bool some_gradient = false;
  for (const auto& batch : recorder.candidates) {
    // A trial point (1), or a central stencil (2n = 6) with or without its
    // base point.
    const std::size_t k = batch.size();
    EXPECT_TRUE(k == 1 || k == 6 || k == 7) << k;
    some_gradient = some_gradient || k >= 6;
  }
  EXPECT_TRUE(some_gradient);
}

TEST(IpoptTest, SolvesInTwoThreadsNeverOverlap) {
  // MUMPS is not thread-safe, so runSearch serializes Ipopt solves. A solve
  // evaluates only inside its own OptimizeTNLP, so overlapping solves would
  // show as two evaluators active at once.
  std::atomic<int> active{0};
  std::atomic<int> most{0};
  Problem p = hs071Problem();
  p.evaluate = [&](const std::vector<Point>& batch) {
    const int now = ++active;
    int seen = most.load();
    while (now > seen && !most.compare_exchange_weak(seen, now)) {
    }
    // Widen the window in which an overlap would be seen.
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    std::vector<Evaluation> out = serial(hs071)(batch);
    --active;
    return out;
  };
  const Settings s = settingsFor("ipopt", 2000);
  Result a, b;
  std::thread t1([&] { a = runSearch(p, s); });
  std::thread t2([&] { b = runSearch(p, s); });
  t1.join();
  t2.join();
  EXPECT_EQ(most.load(), 1);
  expectIdentical(a, b);
  // As in Hs071Test with the default step h = 1e-4 (measured 1e-8).
  EXPECT_NEAR(a.best_objective, kHs071Optimum, 1e-5);
}

}  // namespace
}  // namespace hoptune::optimize::search
