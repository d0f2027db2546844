// Tests of regression_jacobian.h on closed-form maps: exact on an affine map,
// the averaged multipliers on a map with sample-sized jumps (where a central
// difference fails), held coordinates, determinism over thread counts, and
// its errors.
#include "poincare/regression_jacobian.h"

#include <omp.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "poincare/floquet.h"
#include "poincare/jacobian.h"
#include "test_maps.h"

namespace hoptune::poincare::testing {
namespace {

// A contraction with a complex pair 0.8·e^{±0.7i} and reals 0.5 and 0.2, not
// normal, around x* with unequal scales (the Jacobian in state units is
// D·S·D⁻¹ of the scaled one).
struct Spiral4 {
  ::Eigen::Matrix4d S;  // scaled
  ::Eigen::Matrix4d A;  // in state units
  ::Eigen::Vector4d x_star{1.0, -1.0, 0.5, 2.0};
  ::Eigen::Vector4d scales{0.1, 1.0, 0.01, 0.5};
  Spiral4() {
    const double r = 0.8, w = 0.7;
    ::Eigen::Matrix4d B = ::Eigen::Matrix4d::Zero();
    B.topLeftCorner<2, 2>() << r * std::cos(w), -r * std::sin(w), r * std::sin(w), r * std::cos(w);
    B(2, 2) = 0.5;
    B(3, 3) = 0.2;
    ::Eigen::Matrix4d T;
    T << 1, 0.5, 0.2, 0, 0, 1, 0.3, 0.1, 0.1, 0, 1, 0.2, 0, 0.3, 0, 1;
    S = T * B * T.inverse();
    A = scales.asDiagonal() * S * scales.cwiseInverse().asDiagonal();
  }
  std::vector<std::string> names() const { return {"a", "b", "c", "d"}; }
};

double maxScaledDistance(const ::Eigen::VectorXd& a, const ::Eigen::VectorXd& b,
                         const ::Eigen::VectorXd& scales) {
  return (a - b).cwiseQuotient(scales).cwiseAbs().maxCoeff();
}

TEST(RegressionJacobianTest, ExactOnAnAffineMap) {
  const Spiral4 m;
  MapPool pool(affineFactory(m.A, m.x_star, m.names(), m.scales));
  // Centred away from the fixed point: the affine fit still finds it.
  const ::Eigen::Vector4d center = m.x_star + ::Eigen::Vector4d(0.03, -0.2, 0.004, 0.1);
  RegressionOptions o;
  o.pairs = 12;
  const RegressionResult r = regressionJacobian(pool, center, {}, o);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.evaluations, 24);
  EXPECT_LT((r.scaled - m.S).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((r.jacobian - m.A).cwiseAbs().maxCoeff(), 1e-9);
  ASSERT_EQ(r.fixed_point.size(), 4);
  EXPECT_LT(maxScaledDistance(r.fixed_point, m.x_star, m.scales), 1e-10);
  // x* − centre is (−0.3, 0.2, −0.4, −0.2) scaled, outside the ±0.2 cloud.
  EXPECT_FALSE(r.fixed_point_inside);
  o.amplitude = 0.5;
  EXPECT_TRUE(regressionJacobian(pool, center, {}, o).fixed_point_inside);
  o.amplitude = 0.2;
  const ::Eigen::Vector4d image = m.x_star + m.A * (center - m.x_star);
  EXPECT_LT(maxScaledDistance(r.image_center, image, m.scales), 1e-10);
  EXPECT_NEAR(r.spectral_radius, 0.8, 1e-10);
  EXPECT_LT(r.residual_rms.maxCoeff(), 1e-10);
  // Exact data: every bootstrap resample gives the same fit.
  EXPECT_GT(r.bootstrap, 300);
  EXPECT_NEAR(r.radius_lower, 0.8, 1e-9);
  EXPECT_NEAR(r.radius_upper, 0.8, 1e-9);
}

// The affine spiral plus a sawtooth of period δ in output b driven by x_a:
// the map jumps by δ·scale_b every δ·scale_a of x_a, as the stride map of a
// sampled controller jumps when lift-off moves to the next sample. Averaged
// over many teeth the sawtooth has zero slope, so the averaged multipliers
// are those of the spiral.
MapFactory sawtoothSpiral(const Spiral4& m, double delta) {
  return functionFactory(m.names(), m.scales, [m, delta](const ::Eigen::VectorXd& x) {
    ::Eigen::VectorXd y = m.x_star + m.A * (x - m.x_star);
    const double u = (x[0] - m.x_star[0]) / m.scales[0] / delta + 0.37;
    y[1] += m.scales[1] * delta * (u - std::floor(u) - 0.5);
    return MapResult::success(y, 1.0);
  });
}

TEST(RegressionJacobianTest, AveragesOverJumpsThatMisleadACentralDifference) {
  const Spiral4 m;
  const double delta = 0.01;  // jump size and tooth width, scaled
  MapPool pool(sawtoothSpiral(m, delta));
  // The central difference sees the sawtooth's slope (1 per scaled unit) in
  // ∂b'/∂a, and its radius is off by far more than the jitter.
  const JacobianResult fd = finiteDifferenceJacobians(pool, m.x_star, {1e-6}).front();
  ASSERT_TRUE(fd.ok) << fd.failure;
  EXPECT_NEAR(fd.scaled(1, 0) - m.S(1, 0), 1.0, 1e-6);
  const double rho_fd = std::abs(sortedEigenvalues(fd.scaled).front());
  EXPECT_GT(std::abs(rho_fd - 0.8), 0.05);

  RegressionOptions o;  // amplitude 0.2 = 20 teeth
  o.pairs = 40;
  const RegressionResult r = regressionJacobian(pool, m.x_star, {}, o);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_NEAR(r.spectral_radius, 0.8, 0.02);
  EXPECT_LE(r.radius_lower, 0.8);
  EXPECT_GE(r.radius_upper, 0.8);
  EXPECT_LT(r.radius_upper - r.radius_lower, 0.05);
  EXPECT_LT(std::abs(r.scaled(1, 0) - m.S(1, 0)), 0.1);
  // The unexplained part is the sawtooth (uniform, RMS δ/√12) in b only.
  EXPECT_NEAR(r.residual_rms[1], delta / std::sqrt(12.0), 0.3 * delta / std::sqrt(12.0));
  EXPECT_LT(r.residual_rms[0], 1e-10);
  EXPECT_LT(r.residual_rms[2], 1e-10);
  EXPECT_GT(r.explained[1], 0.99);
  EXPECT_TRUE(r.fit_adequate);
}

TEST(RegressionJacobianTest, AHorizonFitsTheMultiStrideMapAndReportsPerStrideRadii) {
  const Spiral4 m;
  MapPool pool(affineFactory(m.A, m.x_star, m.names(), m.scales));
  RegressionOptions o;
  o.pairs = 12;
  o.horizon = 3;
  const RegressionResult r = regressionJacobian(pool, m.x_star, {}, o);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.horizon, 3);
  EXPECT_EQ(r.evaluations, 24 * 3);  // each start runs h strides for its one pair
  const ::Eigen::Matrix4d S3 = m.S * m.S * m.S;
  EXPECT_LT((r.scaled - S3).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(r.spectral_radius, 0.8, 1e-9) << "the per-stride radius is ρ(S³)^(1/3)";
  EXPECT_NEAR(r.radius_upper, 0.8, 1e-9);
  ASSERT_EQ(r.fixed_point.size(), 4);
  EXPECT_LT(maxScaledDistance(r.fixed_point, m.x_star, m.scales), 1e-10);

  // Jitter of a sample's size in b: the per-stride radius of the 3-stride
  // fit is still the spiral's, within its interval, as is the 1-stride one
  // on the same cloud. (The jitter accumulates over the horizon while the
  // root compresses its effect on the radius; neither wins by construction.)
  MapPool jittery(sawtoothSpiral(m, 0.05));
  o.pairs = 24;
  o.amplitude = 0.1;
  o.horizon = 1;
  const RegressionResult one = regressionJacobian(jittery, m.x_star, {}, o);
  o.horizon = 3;
  const RegressionResult three = regressionJacobian(jittery, m.x_star, {}, o);
  ASSERT_TRUE(one.ok && three.ok) << one.failure << three.failure;
  for (const RegressionResult* q : {&one, &three}) {
    EXPECT_LE(q->radius_lower, 0.8) << "horizon " << q->horizon;
    EXPECT_GE(q->radius_upper, 0.8) << "horizon " << q->horizon;
    EXPECT_NEAR(q->spectral_radius, 0.8, 0.05) << "horizon " << q->horizon;
    EXPECT_LT(q->radius_upper - q->radius_lower, 0.15) << "horizon " << q->horizon;
  }

  o.horizon = 0;
  EXPECT_THROW(regressionJacobian(pool, m.x_star, {}, o), std::invalid_argument);
  o.horizon = 21;
  EXPECT_THROW(regressionJacobian(pool, m.x_star, {}, o), std::invalid_argument);
}

// A cloud of 2N pairs starts with the cloud of N (one seeded stream of
// directions), so with a StrideCache the larger cloud simulates only its new
// pairs, and its fit is bit for bit the one it gets with nothing cached.
TEST(RegressionJacobianTest, ACacheServesTheStartsOfASmallerCloudAndChangesNoBit) {
  const Spiral4 m;
  auto applied = std::make_shared<std::atomic<int>>(0);
  const MapFactory jumps = sawtoothSpiral(m, 0.05);
  MapPool pool([jumps, applied] {
    auto inner = std::shared_ptr<ReturnMap>(jumps());
    return std::make_unique<FunctionMap>(std::vector<std::string>{"a", "b", "c", "d"}, inner->stateScales(),
                                         [inner, applied](const ::Eigen::VectorXd& x) {
                                           ++*applied;
                                           return inner->apply(x);
                                         });
  });
  RegressionOptions o;
  o.amplitude = 0.1;
  o.lead = 1;
  o.strides = 2;  // each start runs lead + strides = 3 strides
  o.pairs = 6;
  StrideCache cache;
  const RegressionResult small = regressionJacobian(pool, m.x_star, {}, o, &cache);
  ASSERT_TRUE(small.ok) << small.failure;
  EXPECT_EQ(applied->load(), 12 * 3);
  EXPECT_EQ(small.reused, 0);
  EXPECT_EQ(cache.size(), 12);

  o.pairs = 12;
  *applied = 0;
  const RegressionResult cached = regressionJacobian(pool, m.x_star, {}, o, &cache);
  ASSERT_TRUE(cached.ok) << cached.failure;
  EXPECT_EQ(applied->load(), 12 * 3) << "only the 6 new pairs are simulated";
  EXPECT_EQ(cached.reused, 12 * 3);
  EXPECT_EQ(cached.evaluations, 24 * 3);
  EXPECT_EQ(cache.size(), 24);

  *applied = 0;
  const RegressionResult fresh = regressionJacobian(pool, m.x_star, {}, o);
  EXPECT_EQ(applied->load(), 24 * 3);
  EXPECT_EQ(fresh.reused, 0);
  EXPECT_EQ(fresh.evaluations, cached.evaluations);
  EXPECT_EQ(fresh.scaled, cached.scaled);
  EXPECT_EQ(fresh.image_center, cached.image_center);
  EXPECT_EQ(fresh.spectral_radius, cached.spectral_radius);
  EXPECT_EQ(fresh.radius_lower, cached.radius_lower);
  EXPECT_EQ(fresh.radius_upper, cached.radius_upper);
  EXPECT_EQ(fresh.residual_rms, cached.residual_rms);

  // Another amplitude draws other starts: nothing is reused, and a shorter
  // trajectory (one stride fewer) is served from a longer one's prefix.
  o.amplitude = 0.05;
  *applied = 0;
  EXPECT_EQ(regressionJacobian(pool, m.x_star, {}, o, &cache).reused, 0);
  EXPECT_EQ(applied->load(), 24 * 3);
  o.strides = 1;
  *applied = 0;
  const RegressionResult shorter = regressionJacobian(pool, m.x_star, {}, o, &cache);
  EXPECT_EQ(applied->load(), 0);
  EXPECT_EQ(shorter.reused, 24 * 2);
  EXPECT_EQ(shorter.scaled, regressionJacobian(pool, m.x_star, {}, o).scaled);
}

TEST(RegressionJacobianTest, HeldCoordinatesAreNotPerturbedAndAddZeroMultipliers) {
  // Coordinate d is reset by the "section" to 3 at every stride; a, b, c are
  // the spiral's first three coordinates, which d drives until it is reset.
  const Spiral4 m;
  const ::Eigen::Matrix3d S3 = m.S.topLeftCorner<3, 3>();
  const ::Eigen::Vector4d scales = m.scales;
  const ::Eigen::Vector4d x_star(1.0, -1.0, 0.5, 3.0);
  auto factory = functionFactory(m.names(), scales, [=](const ::Eigen::VectorXd& x) {
    const ::Eigen::VectorXd z = (x - x_star).cwiseQuotient(scales);
    ::Eigen::VectorXd y = x_star;
    y.head<3>() += scales.head<3>().cwiseProduct(S3 * z.head<3>() + ::Eigen::Vector3d(0.4, 0, 0) * z[3]);
    return MapResult::success(y, 1.0);
  });
  MapPool pool(factory);
  std::vector<::Eigen::VectorXd> orbit{pool.apply(x_star + ::Eigen::Vector4d(0.01, 0.1, 0, 0.2)).next};
  for (int k = 0; k < 3; ++k) orbit.push_back(pool.apply(orbit.back()).next);
  const std::vector<bool> held = constantCoordinates(orbit, scales);
  ASSERT_EQ(held, (std::vector<bool>{false, false, false, true}));

  RegressionOptions o;
  o.pairs = 8;
  const RegressionResult r = regressionJacobian(pool, x_star, held, o);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.evaluations, 16);
  EXPECT_LT((r.scaled.topLeftCorner<3, 3>() - S3).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EQ(r.scaled.col(3).cwiseAbs().maxCoeff(), 0.0);
  const auto ev = sortedEigenvalues(r.scaled);
  const auto ev3 = sortedEigenvalues(S3);
  ASSERT_EQ(ev.size(), 4u);
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(ev[i] - ev3[i]), 1e-10);
  EXPECT_LT(std::abs(ev[3]), 1e-12);
  // Without holding d, 4 pairs are too few for 4 free coordinates.
  o.pairs = 4;
  EXPECT_THROW(regressionJacobian(pool, x_star, {}, o), std::invalid_argument);
}

// Slow states (a, b) with the spiral's contraction 0.8·e^{±0.7i}, and a fast
// state f that they drive but that does not feed back, plus a jump of up to
// ±1 scaled unit that changes every 1e-4 of a (a servo's sample-dated
// transient). f's row is noise at any useful amplitude.
MapFactory slowWithNoisyFast(::Eigen::Matrix2d S2) {
  return functionFactory({"a", "b", "f"}, ::Eigen::Vector3d(1, 1, 1), [S2](const ::Eigen::VectorXd& x) {
    ::Eigen::VectorXd y(3);
    y.head<2>() = S2 * x.head<2>();
    const double u = x[0] / 1e-4;
    y[2] = 0.5 * x[0] + 2 * (u - std::floor(u) - 0.5);
    return MapResult::success(y, 1.0);
  });
}

TEST(RegressionJacobianTest, ReducedMapIgnoresTheNoiseRowsOfSlavedStates) {
  ::Eigen::Matrix2d S2;
  S2 << 0.8 * std::cos(0.7), -0.8 * std::sin(0.7), 0.8 * std::sin(0.7), 0.8 * std::cos(0.7);
  MapPool pool(slowWithNoisyFast(S2));
  RegressionOptions o;
  o.amplitude = 0.05;
  o.pairs = 12;
  // Every coordinate: f's row is noise, and its estimate ∂f'/∂f makes a
  // spurious multiplier.
  const RegressionResult full = regressionJacobian(pool, ::Eigen::Vector3d::Zero(), {}, o);
  ASSERT_TRUE(full.ok) << full.failure;
  EXPECT_GT(full.radius_upper, 1.0);
  EXPECT_LT(full.explained[2], 0.5);
  EXPECT_FALSE(full.fit_adequate);
  // The reduced map on (a, b), after one stride that slaves f.
  o.states = {"a", "b"};
  o.lead = 1;
  o.strides = 2;
  const RegressionResult red = regressionJacobian(pool, ::Eigen::Vector3d::Zero(), {}, o);
  ASSERT_TRUE(red.ok) << red.failure;
  EXPECT_EQ(red.fitted, (std::vector<int>{0, 1}));
  EXPECT_EQ(red.evaluations, 2 * 12 * 3);
  EXPECT_EQ(red.rows, 2 * 12 * 2);
  EXPECT_LT((red.scaled.topLeftCorner<2, 2>() - S2).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EQ(red.scaled.col(2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(red.spectral_radius, 0.8, 1e-10);
  EXPECT_NEAR(red.radius_upper, 0.8, 1e-9);
  EXPECT_TRUE(red.fit_adequate);
  EXPECT_GT(red.residual_rms[2], 0.3);  // f's jumps stay visible in the report
  // Unknown and repeated names are refused.
  o.states = {"a", "g"};
  EXPECT_THROW(regressionJacobian(pool, ::Eigen::Vector3d::Zero(), {}, o), std::invalid_argument);
  o.states = {"a", "a"};
  EXPECT_THROW(regressionJacobian(pool, ::Eigen::Vector3d::Zero(), {}, o), std::invalid_argument);
}

TEST(RegressionJacobianTest, SameResultOnOneAndTwoThreads) {
  const Spiral4 m;
  RegressionOptions o;
  o.pairs = 20;
  o.seed = 11;
  RegressionResult r[2];
  for (int t = 0; t < 2; ++t) {
    omp_set_num_threads(t + 1);
    MapPool pool(sawtoothSpiral(m, 0.01));
    r[t] = regressionJacobian(pool, m.x_star, {}, o);
    ASSERT_TRUE(r[t].ok) << r[t].failure;
  }
  EXPECT_EQ(r[0].scaled, r[1].scaled);
  EXPECT_EQ(r[0].radius_lower, r[1].radius_lower);
  EXPECT_EQ(r[0].radius_upper, r[1].radius_upper);
  // A different seed draws a different cloud.
  o.seed = 12;
  MapPool pool(sawtoothSpiral(m, 0.01));
  EXPECT_NE(regressionJacobian(pool, m.x_star, {}, o).scaled, r[0].scaled);
}

TEST(RegressionJacobianTest, AFailedStrideFailsTheFitAndNamesIt) {
  const Spiral4 m;
  // The map fails where a > x*_a + 0.015 (the cloud reaches 0.02 = 0.2 of 0.1).
  auto factory = functionFactory(m.names(), m.scales, [m](const ::Eigen::VectorXd& x) {
    if (x[0] > m.x_star[0] + 0.015) return MapResult::failed("fell");
    return MapResult::success(m.x_star + m.A * (x - m.x_star), 1.0);
  });
  MapPool pool(factory);
  RegressionOptions o;
  o.pairs = 10;
  const RegressionResult r = regressionJacobian(pool, m.x_star, {}, o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("fell"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("smaller amplitude"), std::string::npos) << r.failure;
  o.amplitude = 0.1;  // now inside
  EXPECT_TRUE(regressionJacobian(pool, m.x_star, {}, o).ok);
}

TEST(RegressionJacobianTest, InvalidOptionsNameTheField) {
  const Spiral4 m;
  MapPool pool(affineFactory(m.A, m.x_star, m.names(), m.scales));
  auto message = [&](RegressionOptions o) {
    try {
      regressionJacobian(pool, m.x_star, {}, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  RegressionOptions o;
  o.amplitude = 0;
  EXPECT_NE(message(o).find("'amplitude'"), std::string::npos) << message(o);
  o = {};
  o.confidence = 1.5;
  EXPECT_NE(message(o).find("'confidence'"), std::string::npos) << message(o);
  o = {};
  o.pairs = 3;
  EXPECT_NE(message(o).find("'pairs'"), std::string::npos) << message(o);
  EXPECT_NE(message(o).find("(5)"), std::string::npos) << message(o);
}

TEST(RegressionJacobianTest, ConstantCoordinatesOfAnOrbit) {
  const ::Eigen::Vector3d scales(1.0, 0.01, 1.0);
  const std::vector<::Eigen::VectorXd> orbit{::Eigen::Vector3d(1.0, 0.0, 2.0),
                                             ::Eigen::Vector3d(1.1, 0.0, 2.0),
                                             ::Eigen::Vector3d(0.9, 1e-16, 2.0 + 1e-9)};
  EXPECT_EQ(constantCoordinates(orbit, scales), (std::vector<bool>{false, true, false}));
  EXPECT_EQ(constantCoordinates({}, scales), (std::vector<bool>{false, false, false}));
}

}  // namespace
}  // namespace hoptune::poincare::testing
