// Tests of poincare.h (the whole analysis and its JSON), decay_check.h,
// basin.h and poincare_plots.h on closed-form maps.
#include "common/process.h"
#include "poincare/poincare.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "poincare/poincare_plots.h"
#include "test_maps.h"

namespace hoptune::poincare::testing {
namespace {

// A contraction with a complex pair 0.8·e^{±0.7i} and a real 0.2, not normal
// (so the state norm of a perturbation oscillates while its modal norm decays
// exactly as 0.8^k), around x* = (1, −1, 0.5) with unequal scales.
struct Spiral {
  ::Eigen::Matrix3d A;
  ::Eigen::Vector3d x_star{1.0, -1.0, 0.5};
  ::Eigen::Vector3d scales{0.1, 1.0, 0.01};
  Spiral() {
    const double r = 0.8, w = 0.7;
    ::Eigen::Matrix3d B;  // real block form
    B << r * std::cos(w), -r * std::sin(w), 0, r * std::sin(w), r * std::cos(w), 0, 0, 0, 0.2;
    ::Eigen::Matrix3d T;  // a change of basis, in scaled coordinates
    T << 1, 0.5, 0.2, 0, 1, 0.3, 0.1, 0, 1;
    A = scales.asDiagonal() * T * B * T.inverse() * scales.cwiseInverse().asDiagonal();
  }
  MapFactory factory() const { return affineFactory(A, x_star, {"a", "b", "c"}, scales); }
};

TEST(PoincareTest, AnalysisOfAnAffineSpiral) {
  const Spiral spiral;
  MapPool pool(spiral.factory());
  AnalysisOptions options;
  options.epsilon = 1e-4;
  const LimitCycleReport r =
      analyzeLimitCycle(pool, spiral.x_star + ::Eigen::Vector3d(0.05, 0.3, -0.004), options);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_TRUE(r.fixed_point.converged);
  // Affine map: one Newton step is exact up to the FD round-off.
  EXPECT_LT((r.fixed_point.x - spiral.x_star).cwiseQuotient(spiral.scales).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(r.floquet.spectral_radius, 0.8, 1e-10);
  EXPECT_NEAR(std::arg(r.floquet.multipliers[0].value), 0.7, 1e-10);
  EXPECT_NEAR(r.floquet.multipliers[2].value.real(), 0.2, 1e-10);
  EXPECT_EQ(r.floquet.verdict, Verdict::kStable);
  ASSERT_TRUE(r.step_study_done);
  // Linear map: only round-off differs between the two steps.
  EXPECT_LT(r.step_study.matrix_disagreement, 1e-9);

  ASSERT_TRUE(r.decay_done);
  ASSERT_TRUE(r.decay.ok) << r.decay.failure;
  EXPECT_TRUE(r.decay.modal);
  EXPECT_NEAR(r.decay.predicted, 0.8, 1e-10);
  // Exact for a linear map in the modal norm (round-off only)…
  EXPECT_NEAR(r.decay.measured, 0.8, 1e-8);
  EXPECT_NEAR(r.decay.fitted, 0.8, 1e-8);
  // …while the state norm of a non-normal map only approximates it.
  EXPECT_NEAR(r.decay.measured_state_norm, 0.8, 0.1);
  EXPECT_EQ(r.decay.trajectories.size(), 2u);
  EXPECT_EQ(r.decay.trajectories[0].strides_used, options.decay.strides);
}

TEST(PoincareTest, DecayCheckStopsAtTheCeilingWhenUnstable) {
  // P(x) = 2x: growth 2 per stride, from 1e-4 to the ceiling 0.1 in 10 strides.
  MapPool pool(affineFactory(::Eigen::MatrixXd::Constant(1, 1, 2.0), ::Eigen::VectorXd::Zero(1),
                             {"q"}, ::Eigen::VectorXd::Ones(1)));
  AnalysisOptions options;
  options.decay.strides = 30;
  const LimitCycleReport r = analyzeLimitCycle(pool, ::Eigen::VectorXd::Constant(1, 0.3), options);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.floquet.verdict, Verdict::kUnstable);
  ASSERT_TRUE(r.decay.ok);
  EXPECT_NEAR(r.decay.measured, 2.0, 1e-9);
  EXPECT_EQ(r.decay.trajectories[0].strides_used, 10);  // 1e-4·2^10 = 0.1024 ≥ ceiling
}

TEST(PoincareTest, JsonReportCarriesTheNumbers) {
  const Spiral spiral;
  MapPool pool(spiral.factory());
  const LimitCycleReport r = analyzeLimitCycle(pool, spiral.x_star);
  ASSERT_TRUE(r.ok);
  const nlohmann::json j = toJson(r);
  EXPECT_TRUE(j.at("ok").get<bool>());
  EXPECT_DOUBLE_EQ(j.at("fixed_point").at("x").at("b").get<double>(), r.fixed_point.x[1]);
  EXPECT_DOUBLE_EQ(j.at("period").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j.at("residual").get<double>(), r.fixed_point.residual);
  ASSERT_EQ(j.at("multipliers").size(), 3u);
  EXPECT_DOUBLE_EQ(j.at("multipliers")[0].at("re").get<double>(), r.floquet.multipliers[0].value.real());
  EXPECT_DOUBLE_EQ(j.at("multipliers")[0].at("im").get<double>(), r.floquet.multipliers[0].value.imag());
  EXPECT_EQ(j.at("multipliers")[0].at("class").get<std::string>(), "stable");
  EXPECT_DOUBLE_EQ(j.at("spectral_radius").get<double>(), r.floquet.spectral_radius);
  EXPECT_EQ(j.at("verdict").get<std::string>(), "stable");
  EXPECT_TRUE(j.at("dominant").at("eigenvector_scaled").contains("c"));
  EXPECT_FALSE(j.at("dominant").at("largest_components").empty());
  EXPECT_TRUE(j.at("step_size_study").contains("matrix_disagreement"));
  EXPECT_TRUE(j.at("step_size_study").contains("multiplier_disagreement"));
  EXPECT_DOUBLE_EQ(j.at("decay").at("predicted").get<double>(), r.decay.predicted);
  EXPECT_DOUBLE_EQ(j.at("decay").at("measured").get<double>(), r.decay.measured);
  EXPECT_EQ(j.at("states")[2].at("name").get<std::string>(), "c");
}

TEST(PoincareTest, FailedFixedPointIsAReport) {
  MapPool pool(functionFactory({"q"}, ::Eigen::VectorXd::Ones(1), [](const ::Eigen::VectorXd&) {
    return MapResult::failed("fell");
  }));
  const LimitCycleReport r = analyzeLimitCycle(pool, ::Eigen::VectorXd::Zero(1));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("fell"), std::string::npos) << r.failure;
  EXPECT_FALSE(toJson(r).at("ok").get<bool>());
}

// A drift P(x) = x + 0.5 has no fixed point: Newton cannot reduce the
// residual, and with linearize_below_residual the analysis ends there.
TEST(PoincareTest, NoCycleEndsBeforeTheJacobiansWhenAsked) {
  std::atomic<int> applied{0};
  MapPool pool(functionFactory({"q"}, ::Eigen::VectorXd::Ones(1), [&applied](const ::Eigen::VectorXd& x) {
    ++applied;
    return MapResult::success((x.array() + 0.5).matrix(), 1.0);
  }));
  AnalysisOptions o;
  o.require_convergence = false;
  o.fixed_point.max_iterations = 2;
  o.linearize_below_residual = 1e-3;
  const LimitCycleReport r = analyzeLimitCycle(pool, ::Eigen::VectorXd::Zero(1), o);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.skipped_without_cycle);
  EXPECT_NE(r.failure.find("no period-one cycle"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("skipped"), std::string::npos) << r.failure;
  EXPECT_FALSE(r.floquet.ok);
  EXPECT_FALSE(r.decay_done);
  EXPECT_DOUBLE_EQ(r.fixed_point.residual, 0.5);
  const int after_skip = applied.load();

  // The same analysis without the option linearizes at the last point
  // (more map evaluations: the Jacobians and the decay check).
  applied = 0;
  o.linearize_below_residual = std::numeric_limits<double>::infinity();
  const LimitCycleReport full = analyzeLimitCycle(pool, ::Eigen::VectorXd::Zero(1), o);
  EXPECT_FALSE(full.skipped_without_cycle);
  EXPECT_TRUE(full.floquet.ok);
  EXPECT_GT(applied.load(), after_skip);
}

// P(x) = x² + y·0, y ← 0.5 y: x* = (0, 0) attracts |x| < 1; |x| > 1 diverges
// and the map "falls" once |x| > 2.
MapFactory squareFactory() {
  return functionFactory({"x", "y"}, ::Eigen::Vector2d(1.0, 1.0), [](const ::Eigen::VectorXd& p) {
    if (std::abs(p[0]) > 2) return MapResult::failed("fell");
    return MapResult::success(::Eigen::Vector2d(p[0] * p[0], 0.5 * p[1]), 1.0);
  });
}

TEST(BasinTest, GridClassifiesRecoveredFailedAndStuck) {
  MapPool pool(squareFactory());
  BasinOptions options;
  options.axes = {{"x", -1.5, 1.5, 7}, {"y", 0.0, 0.4, 2}};
  options.max_strides = 30;
  const BasinTable t = estimateBasin(pool, ::Eigen::Vector2d::Zero(), options);
  ASSERT_EQ(t.points.size(), 14u);
  // Last axis fastest: point 2·i + j has x = −1.5 + 0.5 i, y = 0.4 j.
  for (int i = 0; i < 7; ++i) {
    for (int j = 0; j < 2; ++j) {
      const BasinPoint& p = t.points[static_cast<std::size_t>(2 * i + j)];
      const double x = -1.5 + 0.5 * i;
      EXPECT_DOUBLE_EQ(p.offsets[0], x);
      EXPECT_DOUBLE_EQ(p.offsets[1], 0.4 * j);
      EXPECT_EQ(p.recovered, std::abs(x) < 1) << "x = " << x;
      // |x| = 1.5 → 2.25 → the next stride fails; |x| = 1 stays at 1 forever.
      EXPECT_EQ(!p.failure.empty(), std::abs(x) > 1) << "x = " << x;
    }
  }
  EXPECT_EQ(t.recovered, 6);
  EXPECT_EQ(t.failed, 4);
  // The start (0, 0) is at the fixed point already: recovered after 0 strides.
  EXPECT_EQ(t.points[6].strides, 0);

  const std::string csv = basinCsv(t);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "x,y,recovered,strides,final_distance,failure");
  EXPECT_NE(csv.find("\"fell\""), std::string::npos);
  const nlohmann::json j = toJson(t, pool.names());
  EXPECT_EQ(j.at("recovered").get<int>(), 6);
  EXPECT_EQ(j.at("points").size(), 14u);
}

TEST(BasinTest, RejectsBadAxes) {
  MapPool pool(squareFactory());
  BasinOptions options;
  EXPECT_THROW(estimateBasin(pool, ::Eigen::Vector2d::Zero(), options), std::invalid_argument);
  options.axes = {{"x", 0, 1, 2}, {"x", 0, 1, 2}};
  EXPECT_THROW(estimateBasin(pool, ::Eigen::Vector2d::Zero(), options), std::invalid_argument);
  options.axes = {{"z", 0, 1, 2}};
  EXPECT_THROW(estimateBasin(pool, ::Eigen::Vector2d::Zero(), options), std::invalid_argument);
  options.axes = {{"x", 1, 0, 2}};
  EXPECT_THROW(estimateBasin(pool, ::Eigen::Vector2d::Zero(), options), std::invalid_argument);
}

// True if the file starts with the PNG signature.
bool isPng(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  in.read(head, 8);
  return in && std::string(head + 1, 3) == "PNG";
}

TEST(PlotTest, WritesMultiplierDecayReturnMapAndBasinFigures) {
  if (!common::programOnPath("gnuplot")) GTEST_SKIP() << "gnuplot not installed";
  const Spiral spiral;
  MapPool pool(spiral.factory());
  const LimitCycleReport r = analyzeLimitCycle(pool, spiral.x_star);
  ASSERT_TRUE(r.ok);
  char tmpl[] = "/tmp/hoptune_plot_test_XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string dir = std::string(tmpl) + "/with 'quote";
  auto allFiles = [&](const std::string& stem) {
    for (const char* ext : {".png", ".svg", ".gp", ".dat"})
      EXPECT_TRUE(std::ifstream(dir + "/" + stem + ext).good()) << stem << ext;
  };
  const PlotResult m = writeMultiplierPlot(r.floquet, dir);
  ASSERT_TRUE(m.ok) << m.message;
  EXPECT_TRUE(isPng(m.png));
  allFiles("multipliers");
  const PlotResult d = writeDecayPlot(r.decay, dir);
  ASSERT_TRUE(d.ok) << d.message;
  EXPECT_TRUE(isPng(d.png));
  allFiles("decay");
  const PlotResult rm = writeReturnMapPlot(r.decay, r.fixed_point.x, 0, "a", "m", dir);
  ASSERT_TRUE(rm.ok) << rm.message;
  allFiles("return_map");
  const PlotResult sw = writeSweepPlot({0.0, 0.5, 1.0}, {0.8, 6.0, 2300.0}, {true, true, false}, dir);
  ASSERT_TRUE(sw.ok) << sw.message;
  allFiles("sweep");

  MapPool square(squareFactory());
  BasinOptions options;
  options.axes = {{"x", -1.5, 1.5, 7}, {"y", 0.0, 0.4, 2}};
  const BasinTable t = estimateBasin(square, ::Eigen::Vector2d::Zero(), options);
  const PlotResult b = writeBasinPlot(t, dir);
  ASSERT_TRUE(b.ok) << b.message;
  EXPECT_TRUE(isPng(b.png));
  allFiles("basin");
  writeBasinCsv(t, dir + "/basin.csv");
  EXPECT_TRUE(std::ifstream(dir + "/basin.csv").good());
  // HOPTUNE_KEEP_TEST_FIGURES keeps the pictures to look at.
  if (std::getenv("HOPTUNE_KEEP_TEST_FIGURES") == nullptr)
    std::filesystem::remove_all(std::string(tmpl));  // no shell
}

/// The rows of index `index` of a gnuplot .dat (indexes separated by two
/// blank lines; comment lines skipped).
std::vector<std::pair<double, double>> indexRows(const std::string& dat, int index) {
  std::istringstream in(dat);
  std::string line;
  int blanks = 0, current = 0;
  std::vector<std::pair<double, double>> out;
  while (std::getline(in, line)) {
    if (line.empty()) {
      ++blanks;
      continue;
    }
    if (blanks >= 2) ++current;
    blanks = 0;
    if (line[0] == '#' || current != index) continue;
    std::istringstream row(line);
    double a, b;
    row >> a >> b;
    out.push_back({a, b});
  }
  return out;
}

// A real dominant multiplier 0.6 on the diagonal map x ↦ x* + diag(0.6, 0.3)
// (x − x*): the decay check's iterates of the return map lie on the line of
// slope 0.6 through x*, and the figure's data holds that line, the identity
// line across the data's range and the fixed point on it.
TEST(PlotTest, ReturnMapDataHoldsTheIdentityLineTheIteratesAndTheSlope) {
  ::Eigen::Matrix2d A;
  A << 0.6, 0, 0, 0.3;
  const ::Eigen::Vector2d x_star(2.0, -1.0), scales(1.0, 1.0);
  MapPool pool(affineFactory(A, x_star, {"u", "v"}, scales));
  const LimitCycleReport r = analyzeLimitCycle(pool, x_star);
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_TRUE(r.decay_done);
  EXPECT_EQ(returnMapCoordinate(r.decay, r.scales), 0) << "the dominant mode moves u";
  EXPECT_EQ(returnMapCoordinate(r.decay, r.scales, r.names, {"v"}), 1) << "restricted to v";
  const common::Figure fig =
      returnMapFigure(r.decay, r.fixed_point.x, 0, "u", "m", "return_map", "probe");
  ASSERT_FALSE(fig.body.empty());
  const auto pairs = indexRows(fig.data, 0);
  ASSERT_GE(pairs.size(), 2u) << fig.data;
  for (const auto& [a, b] : pairs) EXPECT_NEAR(b - 2.0, 0.6 * (a - 2.0), 1e-9) << a;
  const auto identity = indexRows(fig.data, 1);
  ASSERT_EQ(identity.size(), 2u) << fig.data;
  for (const auto& [a, b] : identity) EXPECT_EQ(a, b);
  double lo = 1e300, hi = -1e300;
  for (const auto& [a, b] : pairs) {
    lo = std::min({lo, a, b});
    hi = std::max({hi, a, b});
  }
  EXPECT_LT(identity[0].first, lo);  // across the whole range of the data
  EXPECT_GT(identity[1].first, hi);
  const auto fixed = indexRows(fig.data, 2);
  ASSERT_EQ(fixed.size(), 1u);
  EXPECT_NEAR(fixed[0].first, 2.0, 1e-9);
  const auto slope = indexRows(fig.data, 3);
  ASSERT_EQ(slope.size(), 2u);
  EXPECT_NEAR((slope[1].second - slope[0].second) / (slope[1].first - slope[0].first), 0.6, 1e-9);
  EXPECT_NE(fig.body.find("t 'identity x_k+1 = x_k'"), std::string::npos) << fig.body;
  EXPECT_NE(fig.body.find("set xlabel 'u − u* at apex k (m)'"), std::string::npos) << fig.body;
  // A complex pair has no slope line.
  const Spiral spiral;
  MapPool spiral_pool(spiral.factory());
  const LimitCycleReport s = analyzeLimitCycle(spiral_pool, spiral.x_star);
  ASSERT_TRUE(s.ok);
  const common::Figure sf =
      returnMapFigure(s.decay, s.fixed_point.x, 0, "a", "", "return_map", "probe");
  EXPECT_TRUE(indexRows(sf.data, 3).empty()) << sf.data;
  EXPECT_EQ(sf.body.find("slope"), std::string::npos);
}

// Issue 21: the Poincaré sweep was on a linear scale up to 2300. Radii over
// more than two decades go to a log axis; the line ρ = 1 is inside the
// range either way, and speeds without a cycle are marked apart.
TEST(PlotTest, SweepUsesALogAxisWhenTheRadiiSpanDecades) {
  const common::Figure wide =
      sweepFigure({0.0, 0.75, 1.25}, {0.87, 6.0, 2300.0}, {true, true, false}, "sweep", "t");
  EXPECT_NE(wide.body.find("set logscale y"), std::string::npos) << wide.body;
  EXPECT_NE(wide.body.find("set yrange [0.435:4600]"), std::string::npos) << wide.body;
  EXPECT_NE(wide.body.find(", 1 w l"), std::string::npos) << wide.body;
  EXPECT_EQ(wide.data, "0 0.87 1\n0.75 6 1\n1.25 2300 0\n");
  EXPECT_NE(wide.body.find("no fixed point"), std::string::npos);
  const common::Figure narrow =
      sweepFigure({0.0, 0.75, 1.25, 1.5}, {0.87, 6.0, 3.6, NAN}, {}, "sweep", "t");
  EXPECT_EQ(narrow.body.find("logscale"), std::string::npos) << narrow.body;
  EXPECT_NE(narrow.body.find("set yrange [0:6.9]"), std::string::npos) << narrow.body;
  EXPECT_EQ(narrow.data, "0 0.87 1\n0.75 6 1\n1.25 3.6 1\n") << "NaN (no analysis) left out";
  const common::Figure below = sweepFigure({0.0}, {0.5}, {}, "sweep", "t");
  EXPECT_NE(below.body.find("set yrange [0:1.15]"), std::string::npos) << "ρ = 1 off the border";
}

// A multiplier of modulus 200 no longer shrinks the unit circle to a dot:
// the complex plane is clipped and says what lies outside; the moduli
// panel goes to a log axis.
TEST(PlotTest, MultiplierFigureClipsThePlaneAndLogsTheModuli) {
  FloquetResult f;
  f.ok = true;
  auto add = [&](std::complex<double> v, MultiplierKind k) {
    Multiplier m;
    m.value = v;
    m.modulus = std::abs(v);
    m.kind = k;
    f.multipliers.push_back(m);
  };
  add({203.1, 0}, MultiplierKind::kUnstable);
  add({0.3, 0.2}, MultiplierKind::kStable);
  add({1e-3, 0}, MultiplierKind::kStable);
  const common::Figure fig = multiplierFigure(f, "multipliers", "t");
  EXPECT_NE(fig.body.find("set xrange [-1.2:1.2]"), std::string::npos) << fig.body;
  EXPECT_NE(fig.body.find("off scale: |λ| = 203.1"), std::string::npos) << fig.body;
  EXPECT_NE(fig.body.find("set logscale y"), std::string::npos) << fig.body;
  EXPECT_NE(fig.body.find("set multiplot layout 1,2"), std::string::npos);
  EXPECT_NE(fig.body.find("set yrange [0.0003333333333:609.3]"), std::string::npos) << fig.body;
  // Moduli within two decades: a linear axis reaching past |λ| = 1.
  const auto all = f.multipliers;
  f.multipliers = {all[0]};
  EXPECT_NE(multiplierFigure(f, "multipliers", "t").body.find("set yrange [0:223.41]"),
            std::string::npos);
  f.multipliers = {all[1]};
  EXPECT_NE(multiplierFigure(f, "multipliers", "t").body.find("set yrange [0:1.2]"),
            std::string::npos);
}

}  // namespace
}  // namespace hoptune::poincare::testing
