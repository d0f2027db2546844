#include "sim/control_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/kenken_model.h"
#include "sim/simulation.h"

namespace hoptune::sim {
namespace {

/// Records every reading and answers each sample with a distinct current.
class RecordingSource : public InputSource {
 public:
  controller::CurrentCommand update(const controller::SensorReading& r) override {
    readings.push_back(r);
    const double i = 1e-4 * static_cast<double>(readings.size() % 7 + 1);  // ≤ 0.8 mA
    commands.push_back({i, -i});
    return commands.back();
  }
  std::vector<controller::SensorReading> readings;
  std::vector<controller::CurrentCommand> commands;
};

TEST(ControlSamplerTest, SamplesEveryPeriodAndHoldsTheCommand) {
  // Paper sec. 2.2: one timer task at 0.5 ms. Outputs every 0.25 ms fall
  // on the samples and halfway between them.
  ModelParams p;
  p.simulation.output_interval = 0.25e-3;
  KenkenModel model(p);
  RecordingSource source;
  RunOptions opt;
  opt.duration = 0.02;  // in flight: the drop lands at 0.14 s
  const RunResult r = runSimulation(model, &source, opt);
  ASSERT_EQ(r.summary.end, EndReason::kCompleted) << r.summary.detail;
  const double T = p.simulation.control_period;
  // One sample at t = 0 and one per period after it, none twice. Whether
  // the run also samples at its final instant does not matter (nothing is
  // integrated after it), so 40 or 41.
  ASSERT_GE(source.readings.size(), 40u);
  ASSERT_LE(source.readings.size(), 41u);
  for (size_t k = 0; k < source.readings.size(); ++k) {
    // Simbody places periodic events on multiples of the period to within
    // its event localisation; 1e-12 s is far below any physical time scale.
    EXPECT_NEAR(source.readings[k].t, k * T, 1e-12) << "sample " << k;
  }
  // Zero-order hold: halfway between two samples the valves carry the
  // command of the sample before.
  int checked = 0;
  for (const Sample& s : r.samples) {
    const long half_periods = std::lround(s.t / (0.5 * T));
    if (half_periods % 2 == 0) continue;  // on a sample: only the midpoints are unambiguous
    const size_t k = static_cast<size_t>(half_periods / 2);  // the sample before
    ASSERT_LT(k, source.commands.size());
    EXPECT_EQ(s.hip_current, source.commands[k].i1) << "t = " << s.t;
    EXPECT_EQ(s.knee_current, source.commands[k].i2) << "t = " << s.t;
    ++checked;
  }
  EXPECT_EQ(checked, 40);
}

TEST(ControlSamplerTest, ReadingIsThePlantStateAtTheSampleTime) {
  // The controller sees exactly what the encoders would read at the sample
  // instant: compare with the recorded plant at the samples that coincide
  // with an output instant (every other one at 1 ms output).
  KenkenModel model{ModelParams{}};
  RecordingSource source;
  RunOptions opt;
  opt.duration = 0.01;
  const RunResult r = runSimulation(model, &source, opt);
  ASSERT_EQ(r.summary.end, EndReason::kCompleted) << r.summary.detail;
  int checked = 0;
  for (const Sample& s : r.samples) {
    for (const controller::SensorReading& m : source.readings) {
      if (std::abs(m.t - s.t) > 1e-12) continue;
      // Same instant, same state: the values agree to the event
      // localisation's effect on the state (a 1e-12 s shift moves the toe
      // by 1e-12 m at 1 m/s).
      EXPECT_NEAR(m.z, s.q.z, 1e-11);
      EXPECT_NEAR(m.x, s.q.x, 1e-11);
      EXPECT_NEAR(m.phi, s.q.phi, 1e-11);
      EXPECT_NEAR(m.q1, s.q.q1, 1e-11);
      EXPECT_NEAR(m.q2, s.q.q2, 1e-11);
      EXPECT_NEAR(m.q3, s.q.q3, 1e-11);
      EXPECT_EQ(m.foot_switch, s.foot_switch);
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);  // t = 0, 1, ..., 9 ms (and 10 ms if sampled at the end)
}

}  // namespace
}  // namespace hoptune::sim
