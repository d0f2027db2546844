// The accuracy contract of the fast integration scheme (issue 16, item 3):
// over 20 s, the model file's scheme (simulation.integrator: sampled, at
// the file's accuracy) agrees with the reference, Simbody's
// Runge–Kutta–Merson at accuracy 1e-9, on the gait metrics of the committed
// 1.0 m/s library gait and of the 2.25 m/s fast gait, and hop by hop on the
// passive drop. Single controlled hops are not compared: the controller
// dates touchdown and lift-off to its 0.5 ms sample, so two valid
// integrations can differ by a few per cent in one hop and agree over 20 s.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "controller/fsm_params.h"
#include "sim/fsm_source.h"
#include "sim/gait_metrics.h"
#include "sim/simulation.h"

namespace hoptune::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kReferenceAccuracy = 1e-9;

std::string sourcePath(const std::string& relative) {
  const char* root = std::getenv("HOPTUNE_SOURCE_DIR");
  return (root ? std::string(root) + "/" : std::string()) + relative;
}

ModelParams fileModel() { return loadModelParams(sourcePath("studies/models/kenken.yaml")); }

ModelParams referenceModel() {
  ModelParams p = fileModel();
  p.simulation.integrator = IntegratorScheme::kRkm;
  p.simulation.accuracy = kReferenceAccuracy;
  return p;
}

struct Gait {
  RunSummary run;
  GaitMetrics metrics;
};

/// 20 s of a committed parameter set from the paper's 0.1 m drop; the
/// metrics are taken over every hop after the fifth (the start transient).
Gait runGait(const ModelParams& mp, const std::string& params_file) {
  const controller::FsmParams p = controller::readFsmParams(sourcePath(params_file));
  KenkenModel model(mp);
  FsmSource source(p);
  RunOptions opt;
  opt.duration = 20.0;
  opt.record = false;
  Gait g;
  g.run = runSimulation(model, &source, opt).summary;
  MetricOptions mo;
  mo.desired_speed = p.xdot_d;
  mo.window = std::max(1, static_cast<int>(g.run.hops.size()) - 5);
  g.metrics = computeGaitMetrics(g.run, model.totalMass(), mp.simulation.gravity, mo);
  return g;
}

void expectContract(const std::string& params_file) {
  const ModelParams fast_params = fileModel();
  ASSERT_EQ(fast_params.simulation.integrator, IntegratorScheme::kSampled)
      << "the contract is about the fast scheme; the model file chose another";
  const Gait fast = runGait(fast_params, params_file);
  const Gait ref = runGait(referenceModel(), params_file);
  ASSERT_FALSE(ref.run.fell()) << params_file << ": the reference run fell: " << ref.run.detail;
  ASSERT_FALSE(fast.run.fell()) << params_file << ": the fast run fell: " << fast.run.detail;
  auto rel = [](double a, double b) { return std::abs(a - b) / std::abs(b); };
  const GaitMetrics& f = fast.metrics;
  const GaitMetrics& r = ref.metrics;
  EXPECT_LT(rel(f.mean_speed, r.mean_speed), 0.01)
      << "mean speed " << f.mean_speed << " vs reference " << r.mean_speed;
  EXPECT_LT(rel(f.mean_apex_height, r.mean_apex_height), 0.01)
      << "apex height " << f.mean_apex_height << " vs " << r.mean_apex_height;
  EXPECT_LT(rel(f.mean_period, r.mean_period), 0.01)
      << "period " << f.mean_period << " vs " << r.mean_period;
  EXPECT_LT(rel(f.cost_of_transport, r.cost_of_transport), 0.01)
      << "cost of transport " << f.cost_of_transport << " vs " << r.cost_of_transport;
  EXPECT_LT(std::abs(f.pitch_min - r.pitch_min), 1 * kDeg)
      << "pitch min " << f.pitch_min / kDeg << " vs " << r.pitch_min / kDeg << " deg";
  EXPECT_LT(std::abs(f.pitch_max - r.pitch_max), 1 * kDeg)
      << "pitch max " << f.pitch_max / kDeg << " vs " << r.pitch_max / kDeg << " deg";
  // Not part of the contract, but what it buys: printed for the record.
  std::printf("%s: fast %ld steps, %ld evaluations; reference %ld steps, %ld evaluations\n"
              "  speed %+.3f %%, apex %+.3f %%, period %+.3f %%, CoT %+.3f %%, pitch "
              "%+.2f / %+.2f deg\n",
              params_file.c_str(), fast.run.steps, fast.run.realizations, ref.run.steps,
              ref.run.realizations, 100 * (f.mean_speed / r.mean_speed - 1),
              100 * (f.mean_apex_height / r.mean_apex_height - 1),
              100 * (f.mean_period / r.mean_period - 1),
              100 * (f.cost_of_transport / r.cost_of_transport - 1),
              (f.pitch_min - r.pitch_min) / kDeg, (f.pitch_max - r.pitch_max) / kDeg);
}

TEST(AccuracyContractTest, LibraryGaitAtOneMetrePerSecond) {
  expectContract("results/gait_library_period_one/v_1.00/best_params.yaml");
}

TEST(AccuracyContractTest, FastGaitAtTwoAndAQuarterMetresPerSecond) {
  expectContract("results/fast_gait/best_params.yaml");
}

TEST(AccuracyContractTest, PassiveDropAgreesHopByHop) {
  // Zero currents, so no controller decision can tell the schemes apart.
  // From the paper's 0.1 m drop the locked leg bounces and the robot tips
  // over after about 0.9 s; until then every touchdown, lift-off and apex
  // (time and hip height) agrees within 0.5 %.
  struct Events {
    std::vector<double> touchdown, lift_off;
    RunSummary run;
    std::vector<Sample> samples;
  };
  auto drop = [](const ModelParams& mp) {
    KenkenModel model(mp);
    RunOptions opt;
    opt.duration = 0.85;
    opt.stop_on_fall = false;
    Events e;
    RunResult r = runSimulation(model, nullptr, opt);
    e.run = r.summary;
    e.samples = std::move(r.samples);
    for (std::size_t k = 1; k < e.samples.size(); ++k) {
      if (e.samples[k].foot_switch && !e.samples[k - 1].foot_switch) e.touchdown.push_back(e.samples[k].t);
      if (!e.samples[k].foot_switch && e.samples[k - 1].foot_switch) e.lift_off.push_back(e.samples[k].t);
    }
    return e;
  };
  const Events fast = drop(fileModel());
  const Events ref = drop(referenceModel());
  ASSERT_GE(ref.touchdown.size(), 2u) << "the drop should land at least twice";
  ASSERT_EQ(fast.touchdown.size(), ref.touchdown.size());
  ASSERT_EQ(fast.lift_off.size(), ref.lift_off.size());
  for (std::size_t k = 0; k < ref.touchdown.size(); ++k)
    EXPECT_NEAR(fast.touchdown[k], ref.touchdown[k], 0.005 * ref.touchdown[k]) << "touchdown " << k;
  for (std::size_t k = 0; k < ref.lift_off.size(); ++k)
    EXPECT_NEAR(fast.lift_off[k], ref.lift_off[k], 0.005 * ref.lift_off[k]) << "lift-off " << k;
  ASSERT_EQ(fast.run.apex_times.size(), ref.run.apex_times.size());
  ASSERT_GE(ref.run.apex_times.size(), 1u);
  for (std::size_t k = 0; k < ref.run.apex_times.size(); ++k)
    EXPECT_NEAR(fast.run.apex_times[k], ref.run.apex_times[k], 0.005 * ref.run.apex_times[k]) << "apex " << k;
  // The hip height along the whole run, sample by sample.
  ASSERT_EQ(fast.samples.size(), ref.samples.size());
  for (std::size_t k = 0; k < ref.samples.size(); k += 10)
    EXPECT_NEAR(fast.samples[k].q.z, ref.samples[k].q.z, 0.005 * ref.samples[k].q.z) << "t = " << ref.samples[k].t;
}

}  // namespace
}  // namespace hoptune::sim
