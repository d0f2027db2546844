// Tests of attractor_basin.h: the Wilson interval against published values,
// the seeded starts, the tail classifier on hand-made trajectories, and the
// whole Monte-Carlo basin on a closed-form map whose coexisting attractors
// (a stable fixed point, two stable period-2 orbits, a stable period-4
// orbit) and their basins are known exactly, with 1 and 2 threads.
#include "common/process.h"
#include "poincare/attractor_basin.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "test_maps.h"

namespace hoptune::poincare::testing {
namespace {

// ------------------------------------------------------------ Wilson

// R. G. Newcombe, "Two-sided confidence intervals for the single
// proportion: comparison of seven methods", Stat. Med. 17 (1998) 857–872,
// Table II, method 3 (Wilson score, no continuity correction), 95 %. The
// table gives 4 decimals, so agreement to 5e-5 is all it can show.
TEST(WilsonIntervalTest, MatchesNewcombesWorkedExamples) {
  struct Case { int k, n; double lo, hi; };
  for (const Case& c : {Case{81, 263, 0.2553, 0.3662}, Case{15, 148, 0.0624, 0.1605},
                        Case{0, 20, 0.0000, 0.1611}, Case{1, 29, 0.0061, 0.1718}}) {
    const Proportion p = wilsonInterval(c.k, c.n);
    EXPECT_EQ(p.successes, c.k);
    EXPECT_EQ(p.trials, c.n);
    EXPECT_DOUBLE_EQ(p.fraction, static_cast<double>(c.k) / c.n);
    EXPECT_NEAR(p.lower, c.lo, 5e-5) << c.k << "/" << c.n;
    EXPECT_NEAR(p.upper, c.hi, 5e-5) << c.k << "/" << c.n;
  }
}

TEST(WilsonIntervalTest, EdgesAndRefusals) {
  // k = 0 and k = n end exactly at 0 and 1, and the interval is symmetric
  // under k → n − k.
  EXPECT_EQ(wilsonInterval(0, 10).lower, 0.0);
  EXPECT_EQ(wilsonInterval(10, 10).upper, 1.0);
  EXPECT_NEAR(wilsonInterval(3, 10).lower, 1 - wilsonInterval(7, 10).upper, 1e-15);
  const Proportion none = wilsonInterval(0, 0);
  EXPECT_EQ(none.lower, 0.0);
  EXPECT_EQ(none.upper, 1.0);
  EXPECT_THROW(wilsonInterval(3, 2), std::invalid_argument);
  EXPECT_THROW(wilsonInterval(-1, 2), std::invalid_argument);
  EXPECT_THROW(wilsonInterval(1, 2, 0.0), std::invalid_argument);
}

// ------------------------------------------------------------ spread and starts

TEST(SpreadTest, ParsesFormatsAndRefuses) {
  const std::vector<StartSpread> s = parseSpread("z=0.01,xd=0.1,phi=0.05,phid=0.5");
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[1].state, "xd");
  EXPECT_EQ(s[1].half_width, 0.1);
  EXPECT_EQ(formatSpread(s), "z=0.01,xd=0.1,phi=0.05,phid=0.5");
  for (const char* bad : {"", "z", "=0.1", "z=", "z=abc", "z=0.1x", "z=0", "z=-1", "z=nan",
                          "z=inf", "z=0.1,z=0.2"})
    EXPECT_THROW(parseSpread(bad), std::invalid_argument) << bad;
  try {
    parseSpread("z=0.01,xd");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'xd'"), std::string::npos) << e.what();
  }
}

TEST(StartOffsetsTest, SeededPerIndexUniformWithinTheSpread) {
  const std::vector<StartSpread> spread = {{"a", 2.0}, {"b", 0.5}};
  // Start i depends on (seed, i) only: the same again, and another seed differs.
  EXPECT_EQ(startOffsets(7, 3, spread), startOffsets(7, 3, spread));
  EXPECT_NE(startOffsets(7, 3, spread), startOffsets(8, 3, spread));
  EXPECT_NE(startOffsets(7, 3, spread), startOffsets(7, 4, spread));
  // Uniform on [−w, w]: every draw inside, and the sample mean and variance
  // of 20000 draws within 5 standard errors of w²/3's and 0's (the standard
  // error of the mean is w/√(3·20000), of the variance about
  // w²·0.3/√20000); deterministic, so this cannot flake.
  const int n = 20000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const std::vector<double> o = startOffsets(1, i, spread);
    ASSERT_LE(std::abs(o[0]), 2.0);
    ASSERT_LE(std::abs(o[1]), 0.5);
    sum += o[0];
    sum2 += o[0] * o[0];
  }
  EXPECT_NEAR(sum / n, 0.0, 5 * 2.0 / std::sqrt(3.0 * n));
  EXPECT_NEAR(sum2 / n, 4.0 / 3, 5 * 4.0 * 0.3 / std::sqrt(n));
}

// ------------------------------------------------------------ the tail classifier

std::vector<::Eigen::VectorXd> sequence(const std::vector<double>& values) {
  std::vector<::Eigen::VectorXd> out;
  for (double v : values) out.push_back(::Eigen::VectorXd::Constant(1, v));
  return out;
}

TailClass classify(const std::vector<double>& values, int period_max = 4) {
  return classifyTrajectory(sequence(values), ::Eigen::VectorXd::Zero(1),
                            ::Eigen::VectorXd::Ones(1), {0}, period_max, 0.01, 1e-3);
}

TEST(ClassifyTrajectoryTest, ReturnedPeriodicAndWandering) {
  EXPECT_EQ(classify({1, 0.5, 0.005}).outcome, Outcome::kReturned);
  // Period 3, confirmed over the last two periods (x_1 … x_7; x_0 is a
  // transient), with the largest recurrence residual of that window.
  const TailClass three = classify({9, 3, 1, 2, 3, 1, 2, 3.0005}, 6);
  EXPECT_EQ(three.outcome, Outcome::kPeriodic);
  EXPECT_EQ(three.period, 3);
  EXPECT_NEAR(three.recurrence, 0.0005, 1e-15);
  // A period-2 sequence is also 4-periodic: the smallest period wins.
  EXPECT_EQ(classify({1, 2, 1, 2, 1, 2, 1, 2, 1}).period, 2);
  // x_K = x_{K−2} alone is not enough: the last two periods must repeat.
  const TailClass almost = classify({5, 7, 1, 2, 1, 6, 1, 2, 1}, 3);
  EXPECT_EQ(almost.outcome, Outcome::kWandering);
  // How far from periodic it is: k = 1 within 1 (k = 2: 4, k = 3: 5).
  EXPECT_EQ(almost.nearest_period, 1);
  EXPECT_EQ(almost.recurrence, 1.0);
  // Period 3 needs six strides: with five it is wandering.
  EXPECT_EQ(classify({2, 3, 1, 2, 3, 1}, 4).outcome, Outcome::kWandering);
  // A fixed point other than x* is period 1.
  const TailClass one = classify({3, 2.5, 2.5, 2.5});
  EXPECT_EQ(one.outcome, Outcome::kPeriodic);
  EXPECT_EQ(one.period, 1);
  EXPECT_NEAR(one.distance, 2.5, 1e-15);
}

// ------------------------------------------------------------ the closed-form map

// x ↦ f(x) with known attractors; y ↦ y/2 + 0.1 x contracts onto each, so
// an orbit's mean y is 0.2 times its mean x (sum the map over one period).
//   |x| < 1       x/2: the fixed point x* = 0;
//   [1, 3)        the period-2 orbit {1.5, 2.5}: [1,2) ↔ [2,3), halving
//                 the distance to the orbit point (mean x 2);
//   [3, 5)        the period-2 orbit {3.5, 4.5} (mean x 4);
//   (−5, −1]      the period-4 orbit −4.5 → −2.5 → −3.5 → −1.5 → −4.5 over
//                 the unit intervals (−5,−4] → (−3,−2] → (−4,−3] → (−2,−1]
//                 (mean x −3);
//   5 ≤ |x| < 6   a rotation of the unit interval by the golden ratio α:
//                 never periodic (‖kα‖ ≥ 0.056 for k ≤ 8) nor near x*;
//   |x| ≥ 6       a fall: "fell forward" (x ≥ 6) or "fell backward".
// The stride period is 1 + x²/100.
MapResult coexisting(const ::Eigen::VectorXd& s) {
  const double x = s[0];
  const double alpha = (std::sqrt(5.0) - 1) / 2;
  const auto towards = [](double from_centre, double to_centre, double v) {
    return to_centre + (v - from_centre) / 2;
  };
  double next = 0;
  if (x >= 6) return MapResult::failed("fell forward: x = " + std::to_string(x));
  if (x <= -6) return MapResult::failed("fell backward: x = " + std::to_string(x));
  if (std::abs(x) < 1)
    next = x / 2;
  else if (x >= 1 && x < 3)
    next = x < 2 ? towards(1.5, 2.5, x) : towards(2.5, 1.5, x);
  else if (x >= 3 && x < 5)
    next = x < 4 ? towards(3.5, 4.5, x) : towards(4.5, 3.5, x);
  else if (x > -5 && x <= -1)
    next = x <= -4   ? towards(-4.5, -2.5, x)
           : x <= -3 ? towards(-3.5, -1.5, x)
           : x <= -2 ? towards(-2.5, -3.5, x)
                     : towards(-1.5, -4.5, x);
  else if (x >= 5)
    next = 5 + std::fmod(x - 5 + alpha, 1.0);
  else
    next = -5 - std::fmod(-x - 5 + alpha, 1.0);
  ::Eigen::VectorXd out(2);
  out << next, s[1] / 2 + 0.1 * x;
  return MapResult::success(out, 1 + x * x / 100);
}

MapFactory coexistingFactory() {
  return functionFactory({"x", "y"}, ::Eigen::Vector2d(1.0, 1.0), coexisting);
}

// The analytic class of a start at x (the basins above).
std::string analyticClass(double x) {
  if (std::abs(x) < 1) return "returned";
  if (x >= 1 && x < 3) return "period2";    // first orbit found in start order, see below
  if (x >= 3 && x < 5) return "period2b";
  if (x > -5 && x <= -1) return "period4";
  if (std::abs(x) < 6) return "wandering";
  return x >= 6 ? "fell forward" : "fell backward";
}

AttractorBasinOptions coexistingOptions(int starts) {
  AttractorBasinOptions o;
  o.starts = starts;
  o.seed = 2026;
  o.spread = {{"x", 7.0}, {"y", 0.5}};
  o.strides = 32;
  o.period_max = 8;
  // x's distance to its attractor halves every stride and y's lags as
  // n·2⁻ⁿ, so the oldest state a period-4 test compares, x_24 of 32, is
  // within about 1e-6 of the orbit (x_16 was within 1.4e-5 in a trial run):
  // a recurrence tolerance of 1e-5 and a return tolerance of 1e-3 sit above
  // that and far below the smallest gap between distinct states (0.056,
  // the rotation's).
  o.return_tolerance = 1e-3;
  o.recurrence_tolerance = 1e-5;
  return o;
}

TEST(AttractorBasinTest, ClassifiesEveryStartAsItsAnalyticBasin) {
  const int n = 400;
  MapPool pool(coexistingFactory());
  const AttractorBasin b = estimateAttractorBasin(pool, ::Eigen::Vector2d::Zero(), coexistingOptions(n));
  ASSERT_EQ(b.starts.size(), static_cast<std::size_t>(n));

  // Three orbits besides x*, ordered by (period, first start): two of
  // period 2 (the one with mean x 2 or 4, whichever a start met first), one
  // of period 4.
  ASSERT_EQ(b.orbits.size(), 3u);
  EXPECT_EQ(b.orbits[0].period, 2);
  EXPECT_EQ(b.orbits[1].period, 2);
  EXPECT_EQ(b.orbits[2].period, 4);
  std::map<double, int> orbit_by_mean;  // analytic mean x → orbit index
  for (std::size_t o = 0; o < b.orbits.size(); ++o) {
    const PeriodicOrbit& orbit = b.orbits[o];
    const double mean = std::round(orbit.mean[0]);
    orbit_by_mean[mean] = static_cast<int>(o);
    // The orbit's mean to the convergence left after 32 strides,
    // its mean y 0.2 times its mean x, and its points.
    EXPECT_NEAR(orbit.mean[0], mean, 1e-5);
    EXPECT_NEAR(orbit.mean[1], 0.2 * mean, 1e-5);
    EXPECT_EQ(orbit.states.size(), static_cast<std::size_t>(orbit.period));
    EXPECT_EQ(orbit.periods.size(), static_cast<std::size_t>(orbit.period));
    EXPECT_NEAR(orbit.max[0] - orbit.min[0], orbit.period == 2 ? 1.0 : 3.0, 1e-5);
    EXPECT_NEAR(orbit.distance_from_fixed_point, mean == -3 ? 1.5 : mean - 0.5, 1e-5);
    EXPECT_EQ(b.starts[static_cast<std::size_t>(orbit.representative)].orbit, static_cast<int>(o));
  }
  ASSERT_EQ(orbit_by_mean.size(), 3u);
  ASSERT_TRUE(orbit_by_mean.count(2) && orbit_by_mean.count(4) && orbit_by_mean.count(-3));

  std::map<std::string, int> count;
  for (const BasinStart& s : b.starts) {
    const std::string expected = analyticClass(s.x0[0]);
    ++count[expected];
    if (expected == "returned") {
      EXPECT_EQ(s.outcome, Outcome::kReturned) << s.index;
      EXPECT_LT(s.strides, 32) << "returned starts stop early";
    } else if (expected == "period2" || expected == "period2b" || expected == "period4") {
      EXPECT_EQ(s.outcome, Outcome::kPeriodic) << s.index << " x0 " << s.x0[0];
      EXPECT_EQ(s.period, expected == "period4" ? 4 : 2) << s.index;
      EXPECT_EQ(s.orbit, orbit_by_mean.at(expected == "period2" ? 2 : expected == "period2b" ? 4 : -3));
      EXPECT_LE(s.recurrence, 1e-5);
      EXPECT_EQ(s.strides, 32);
    } else if (expected == "wandering") {
      EXPECT_EQ(s.outcome, Outcome::kWandering) << s.index << " x0 " << s.x0[0];
      EXPECT_EQ(s.strides, 32);
    } else {
      EXPECT_EQ(s.outcome, Outcome::kFell) << s.index;
      EXPECT_EQ(s.failure.rfind(expected, 0), 0u) << s.failure;
      EXPECT_EQ(s.strides, 0);
    }
  }

  // Counts, fractions and Wilson intervals of each class. The seeded sample
  // is fixed, so the fractions are compared with the analytic basin
  // measures (x0 uniform on [−7, 7]: 2/14 returned, 2/14 and 2/14 on the
  // period-2 orbits, 4/14 on the period-4 one, 2/14 wandering, 2/14 fell)
  // to within 4 binomial standard errors, a margin that only a broken
  // sampler misses.
  const auto check = [&](const Proportion& p, int expected, double measure) {
    EXPECT_EQ(p.successes, expected);
    EXPECT_EQ(p.trials, n);
    const Proportion w = wilsonInterval(expected, n);
    EXPECT_EQ(p.lower, w.lower);
    EXPECT_EQ(p.upper, w.upper);
    EXPECT_NEAR(p.fraction, measure, 4 * std::sqrt(measure * (1 - measure) / n));
  };
  check(b.returned, count["returned"], 2.0 / 14);
  check(b.orbits[static_cast<std::size_t>(orbit_by_mean[2])].share, count["period2"], 2.0 / 14);
  check(b.orbits[static_cast<std::size_t>(orbit_by_mean[4])].share, count["period2b"], 2.0 / 14);
  check(b.orbits[static_cast<std::size_t>(orbit_by_mean[-3])].share, count["period4"], 4.0 / 14);
  check(b.periodic, count["period2"] + count["period2b"] + count["period4"], 8.0 / 14);
  check(b.wandering, count["wandering"], 2.0 / 14);
  check(b.fell, count["fell forward"] + count["fell backward"], 2.0 / 14);
  ASSERT_EQ(b.falls.size(), 2u);
  for (const FallKind& f : b.falls) {
    EXPECT_TRUE(f.kind == "fell forward" || f.kind == "fell backward") << f.kind;
    EXPECT_EQ(f.share.successes, count[f.kind]);
    EXPECT_EQ(b.starts[static_cast<std::size_t>(f.representative)].failure, f.example);
  }
  EXPECT_FALSE(b.stopped);

  // The classes for the report: each with a representative of its own class.
  const std::vector<OutcomeClass> classes = outcomeClasses(b, "x");
  ASSERT_EQ(classes.size(), 6u);
  EXPECT_EQ(classes[0].name, "returned");
  EXPECT_EQ(classes[1].name, "period2");
  EXPECT_EQ(classes[2].name, "period2_2");
  EXPECT_EQ(classes[3].name, "period4");
  EXPECT_EQ(classes[4].name, "wandering");
  EXPECT_EQ(classes[5].name, "fell");
  EXPECT_NE(classes[3].description.find("mean x -3"), std::string::npos) << classes[3].description;
  for (const OutcomeClass& c : classes) {
    const BasinStart& r = b.starts[static_cast<std::size_t>(c.representative)];
    if (c.orbit >= 0) EXPECT_EQ(r.orbit, c.orbit);
    else EXPECT_EQ(toString(r.outcome), c.name);
  }
}

TEST(AttractorBasinTest, SameResultWithOneAndTwoThreadsAndForAPrefix) {
  MapPool pool(coexistingFactory());
  omp_set_num_threads(1);
  const AttractorBasin one = estimateAttractorBasin(pool, ::Eigen::Vector2d::Zero(), coexistingOptions(120));
  omp_set_num_threads(2);
  const AttractorBasin two = estimateAttractorBasin(pool, ::Eigen::Vector2d::Zero(), coexistingOptions(120));
  EXPECT_EQ(pool.lastThreadCount(), 2);
  EXPECT_EQ(toJson(one, "x").dump(), toJson(two, "x").dump());
  EXPECT_EQ(attractorBasinCsv(one), attractorBasinCsv(two));
  // Start i does not depend on N: the first 40 of 120 are a run of 40.
  const AttractorBasin forty = estimateAttractorBasin(pool, ::Eigen::Vector2d::Zero(), coexistingOptions(40));
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(forty.starts[static_cast<std::size_t>(i)].offsets, one.starts[static_cast<std::size_t>(i)].offsets);
    EXPECT_EQ(forty.starts[static_cast<std::size_t>(i)].outcome, one.starts[static_cast<std::size_t>(i)].outcome);
  }
}

TEST(AttractorBasinTest, RefusesBadOptions) {
  MapPool pool(coexistingFactory());
  const ::Eigen::VectorXd x = ::Eigen::Vector2d::Zero();
  const auto refused = [&](const std::function<void(AttractorBasinOptions&)>& change) {
    AttractorBasinOptions o = coexistingOptions(4);
    change(o);
    EXPECT_THROW(estimateAttractorBasin(pool, x, o), std::invalid_argument);
  };
  refused([](AttractorBasinOptions& o) { o.starts = 0; });
  refused([](AttractorBasinOptions& o) { o.period_max = 0; });
  refused([](AttractorBasinOptions& o) { o.strides = 15; });  // < 2 × 8
  refused([](AttractorBasinOptions& o) { o.return_tolerance = 0; });
  refused([](AttractorBasinOptions& o) { o.recurrence_tolerance = NAN; });
  refused([](AttractorBasinOptions& o) { o.spread.clear(); });
  refused([](AttractorBasinOptions& o) { o.spread.push_back({"x", 1.0}); });
  refused([](AttractorBasinOptions& o) { o.spread = {{"nope", 1.0}}; });
  refused([](AttractorBasinOptions& o) { o.spread = {{"x", -1.0}}; });
  refused([](AttractorBasinOptions& o) { o.distance_states = {"nope"}; });
  EXPECT_THROW(estimateAttractorBasin(pool, ::Eigen::VectorXd::Zero(3), coexistingOptions(4)),
               std::invalid_argument);
}

// True if the file starts with the PNG signature.
bool isPng(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  in.read(head, 8);
  return in && std::string(head + 1, 3) == "PNG";
}

TEST(AttractorBasinTest, ReportsJsonCsvMarkdownAndPlot) {
  MapPool pool(coexistingFactory());
  const AttractorBasin b = estimateAttractorBasin(pool, ::Eigen::Vector2d::Zero(), coexistingOptions(60));
  const nlohmann::json j = toJson(b, "x");
  EXPECT_EQ(j.at("starts"), 60);
  EXPECT_EQ(j.at("points").size(), 60u);
  EXPECT_EQ(j.at("spread").at("x"), 7.0);
  EXPECT_EQ(j.at("orbits").size(), b.orbits.size());
  int total = 0;
  for (const auto& c : j.at("classes")) total += c.at("share").at("count").get<int>();
  EXPECT_EQ(total, 60);
  EXPECT_EQ(j.at("returned").at("count"), b.returned.successes);

  const std::string csv = attractorBasinCsv(b, "x");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 61);
  EXPECT_EQ(csv.rfind("index,x,y,outcome,class,", 0), 0u);

  const std::string md = attractorBasinMarkdown(b, "x", "basin_mc.png", [](const OutcomeClass& c) {
    return "`replay " + c.name + "`";
  });
  EXPECT_NE(md.find("## Basin of attraction (Monte Carlo)"), std::string::npos);
  EXPECT_NE(md.find("`replay period4`"), std::string::npos);
  EXPECT_NE(md.find("fell forward"), std::string::npos);
  EXPECT_NE(md.find("![basin, Monte Carlo](basin_mc.png)"), std::string::npos);

  EXPECT_NE(writeAttractorBasinPlot(b, "x", "nope", "/tmp", "unused", "t"), "");
  if (!common::programOnPath("gnuplot")) GTEST_SKIP() << "gnuplot not installed";
  char tmpl[] = "/tmp/hoptune_attractor_basin_XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string dir = std::string(tmpl) + "/with 'quote";
  EXPECT_EQ(writeAttractorBasinPlot(b, "x", "y", dir, "basin_mc", "it's a title", "x"), "");
  EXPECT_TRUE(isPng(dir + "/basin_mc.png"));
  for (const char* ext : {".svg", ".gp", ".dat"})
    EXPECT_TRUE(std::ifstream(dir + "/basin_mc" + ext).good()) << ext;
  std::filesystem::remove_all(tmpl);
}

}  // namespace
}  // namespace hoptune::poincare::testing
