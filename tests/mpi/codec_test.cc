// The lossless messages of the MPI distribution (parallel/byte_codec.h,
// optimize/scenario_score_codec.h) and the batch of one process
// (parallel/cluster.h): what a rank sends is what the others read, bit for
// bit, and a damaged message is refused, never read past its end.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "optimize/scenario_score_codec.h"
#include "parallel/byte_codec.h"
#include "parallel/cluster.h"

namespace hoptune {
namespace {

std::uint64_t bitsOf(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

double fromBits(std::uint64_t b) {
  double v;
  std::memcpy(&v, &b, sizeof v);
  return v;
}

TEST(byte_codec, DoublesRoundTripBitForBitIncludingNaNPayloadsAndSignedZeros) {
  const std::vector<double> values = {0.0,
                                      -0.0,
                                      1.0 / 3.0,
                                      std::numeric_limits<double>::denorm_min(),
                                      -std::numeric_limits<double>::infinity(),
                                      fromBits(0x7ff8000000000123ULL),  // a NaN with a payload
                                      fromBits(0xfff4000000000001ULL)};
  parallel::ByteWriter w;
  w.f64s(values);
  w.i32(-7);
  w.str(std::string("a\0b", 3));
  w.boolean(true);
  const std::string bytes = w.take();
  parallel::ByteReader r(bytes);
  const std::vector<double> back = r.f64s();
  ASSERT_EQ(back.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) EXPECT_EQ(bitsOf(back[i]), bitsOf(values[i])) << i;
  EXPECT_EQ(r.i32(), -7);
  EXPECT_EQ(r.str(), std::string("a\0b", 3));
  EXPECT_TRUE(r.boolean());
  EXPECT_NO_THROW(r.finish());
}

TEST(byte_codec, ATruncatedOrOverlongMessageIsRefused) {
  parallel::ByteWriter w;
  w.str("twelve bytes");
  const std::string bytes = w.take();
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    const std::string part = bytes.substr(0, cut);
    parallel::ByteReader r(part);
    EXPECT_THROW(r.str(), parallel::ByteCodecError) << cut;
  }
  const std::string longer = bytes + "x";
  parallel::ByteReader r(longer);
  EXPECT_EQ(r.str(), "twelve bytes");
  EXPECT_THROW(r.finish(), parallel::ByteCodecError);
  // A length that claims more than the message holds.
  parallel::ByteWriter huge;
  huge.u64(1ULL << 60);
  const std::string h = huge.take();
  parallel::ByteReader rh(h);
  EXPECT_THROW(rh.f64s(), parallel::ByteCodecError);
}

optimize::ScenarioScore sampleScore() {
  optimize::ScenarioScore s;
  s.label = "v=1.00 m1";
  s.failed = true;
  s.reason = "fell: pitch beyond the limit";
  s.cost = 1.0 / 7.0;
  s.constraints = {-0.25, 10.0, std::nan("")};
  s.terms.speed_rms = 0.1;
  s.terms.period = 1e-3;
  s.terms.apex = 2e-2;
  s.terms.pitch = 0.3;
  s.terms.hop_variation = 0.04;
  s.terms.cost_of_transport = 1.7;
  s.terms.energy_per_hop = 0.12;
  s.terms.spectral_radius = 0.85;
  s.metrics.hops = 11;
  s.metrics.fell = true;
  s.metrics.end_reason = "fell";
  s.metrics.fall_detail = "pitch";
  s.metrics.duration = 2.5;
  s.metrics.mean_speed = 0.97;
  s.metrics.speed_error = -0.03;
  s.metrics.mean_period = 0.41;
  s.metrics.mean_stance_time = 0.18;
  s.metrics.mean_apex_height = 0.52;
  s.metrics.pitch_min = -0.2;
  s.metrics.pitch_max = 0.25;
  s.metrics.supply_energy_per_hop = 120.5;
  s.metrics.cost_of_transport = 1.7;
  s.metrics.steady = true;
  s.metrics.hops_to_converge = 4;
  s.leg_angle_max = 0.31;
  return s;
}

TEST(scenario_score_codec, EveryFieldRoundTrips) {
  const optimize::ScenarioScore s = sampleScore();
  const std::string bytes = optimize::encodeScenarioScore(s);
  const optimize::ScenarioScore d = optimize::decodeScenarioScore(bytes);
  EXPECT_EQ(d.label, s.label);
  EXPECT_EQ(d.failed, s.failed);
  EXPECT_EQ(d.reason, s.reason);
  EXPECT_EQ(bitsOf(d.cost), bitsOf(s.cost));
  ASSERT_EQ(d.constraints.size(), s.constraints.size());
  for (std::size_t i = 0; i < s.constraints.size(); ++i)
    EXPECT_EQ(bitsOf(d.constraints[i]), bitsOf(s.constraints[i]));
  EXPECT_EQ(d.terms.spectral_radius, s.terms.spectral_radius);
  EXPECT_EQ(d.terms.energy_per_hop, s.terms.energy_per_hop);
  EXPECT_EQ(d.metrics.hops, s.metrics.hops);
  EXPECT_EQ(d.metrics.fall_detail, s.metrics.fall_detail);
  EXPECT_EQ(d.metrics.supply_energy_per_hop, s.metrics.supply_energy_per_hop);
  EXPECT_EQ(d.metrics.steady, s.metrics.steady);
  EXPECT_EQ(d.metrics.hops_to_converge, s.metrics.hops_to_converge);
  EXPECT_EQ(d.leg_angle_max, s.leg_angle_max);
  // Encoding what was decoded gives the same bytes: nothing is lost.
  EXPECT_EQ(optimize::encodeScenarioScore(d), bytes);
  // Every change of one field changes the bytes (the codec covers it).
  optimize::ScenarioScore t = s;
  t.metrics.mean_stance_time = std::nextafter(t.metrics.mean_stance_time, 1.0);
  EXPECT_NE(optimize::encodeScenarioScore(t), bytes);
}

TEST(scenario_score_codec, ADamagedScoreIsRefused) {
  const std::string bytes = optimize::encodeScenarioScore(sampleScore());
  EXPECT_THROW(optimize::decodeScenarioScore(bytes.substr(0, bytes.size() - 1)),
               parallel::ByteCodecError);
  EXPECT_THROW(optimize::decodeScenarioScore(bytes + "\x01"), parallel::ByteCodecError);
  EXPECT_THROW(optimize::decodeScenarioScore(""), parallel::ByteCodecError);
}

TEST(cluster, OneProcessRunsTheBatchHereInIndexOrderAndReportsEachTaskOnce) {
  ASSERT_EQ(parallel::size(), 1);  // not started by mpirun
  EXPECT_FALSE(parallel::distributed());
  std::vector<int> arrivals(40, 0);
  parallel::Batch b;
  b.what = "test tasks";
  b.run = [](int i) { return std::to_string(i * i); };
  b.arrived = [&](int i, const std::string& r, int rank) {
    ++arrivals[static_cast<std::size_t>(i)];
    EXPECT_EQ(r, std::to_string(i * i));
    EXPECT_EQ(rank, 0);
  };
  b.describe = [](int i) { return "task " + std::to_string(i); };
  const parallel::BatchResult out = parallel::runBatch(40, b);
  ASSERT_EQ(out.results.size(), 40u);
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(out.results[static_cast<std::size_t>(i)], std::to_string(i * i));
    EXPECT_EQ(out.ranks[static_cast<std::size_t>(i)], 0);
    EXPECT_EQ(arrivals[static_cast<std::size_t>(i)], 1);
  }
}

}  // namespace
}  // namespace hoptune
