// Tests of study_checkpoint.h: an evaluation record from a candidate's score
// (penalty and means by hand), the candidate and speed keys (exact bits),
// the file's round trip (every field, NaN means, two speeds, the same bytes
// whatever the order of the evaluations), the refusals of load() (missing,
// truncated, foreign and unknown files, each naming the file), and what the
// checkpoint hash keeps. No simulation.
#include "optimize/study_checkpoint.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "optimize/study.h"
#include "study_test_support.h"

namespace hoptune::optimize {
namespace {

using nlohmann::json;
using testing::errorOf;
using testing::readFile;
using testing::ScratchDir;
using testing::sourceResolver;
using testing::writeFile;

constexpr char kHash[] = "00000000c0ffee00";
constexpr char kModel[] = "models/probe.yaml";
constexpr char kModelHash[] = "0000000000decade";

/// A record with every field set to a value of its own; the means are NaN
/// when `failed` (as for a candidate whose every scenario fell).
EvaluationRecord sampleRecord(std::vector<double> u, bool failed) {
  EvaluationRecord r;
  r.u = std::move(u);
  r.cost = 1.0 / 3.0;
  r.penalized = 12.5 + r.u[0];
  r.constraints = {-0.25, 0.1 + r.u[0]};
  r.failed = failed;
  r.reason = failed ? "v=1.00 m1: fell: \"body\" nose hit the ground, at t = 0.7" : "";
  if (!failed) {
    r.speed_rms = 0.0123;
    r.mean_speed = 0.987;
    r.period = 0.4321;
    r.pitch_min = -0.2;
    r.pitch_max = 0.3;
    r.cost_of_transport = 4.5;
    r.spectral_radius = 0.0;
  }
  return r;
}

/// Compares two records field by field; NaN equals NaN (a null in the file).
void expectSameRecord(const EvaluationRecord& a, const EvaluationRecord& b) {
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.penalized, b.penalized);
  EXPECT_EQ(a.constraints, b.constraints);
  EXPECT_EQ(a.failed, b.failed);
  EXPECT_EQ(a.reason, b.reason);
  const double pa[] = {a.speed_rms, a.mean_speed, a.period, a.pitch_min,
                       a.pitch_max, a.cost_of_transport, a.spectral_radius};
  const double pb[] = {b.speed_rms, b.mean_speed, b.period, b.pitch_min,
                       b.pitch_max, b.cost_of_transport, b.spectral_radius};
  for (int i = 0; i < 7; ++i) {
    if (std::isnan(pa[i]))
      EXPECT_TRUE(std::isnan(pb[i])) << "mean " << i;
    else
      EXPECT_EQ(pa[i], pb[i]) << "mean " << i;
  }
}

TEST(StudyCheckpointTest, ARecordPenalizesTheViolationsAndAveragesTheScenariosThatHopped) {
  CandidateScore c;
  c.cost = 2.0;
  c.constraints = {-1.0, 0.5, 2.0};  // only the violations count: 0.25 + 4
  c.failed = true;
  c.reason = "v=1.00 m2: fell";
  ScenarioScore hopped;
  hopped.terms.speed_rms = 0.1;
  hopped.terms.cost_of_transport = 3.0;
  hopped.terms.spectral_radius = 0.5;
  hopped.metrics.mean_speed = 0.9;
  hopped.metrics.mean_period = 0.4;
  hopped.metrics.pitch_min = -0.1;
  hopped.metrics.pitch_max = 0.2;
  ScenarioScore other = hopped;
  other.terms.speed_rms = 0.3;
  other.metrics.mean_speed = 1.1;
  ScenarioScore fell;
  fell.failed = true;
  fell.terms.speed_rms = 100;  // a fallen scenario does not enter the means
  c.scenarios = {hopped, fell, other};

  const EvaluationRecord r = makeEvaluationRecord({0.25, 0.75}, c, 10.0);
  EXPECT_EQ(r.u, (std::vector<double>{0.25, 0.75}));
  EXPECT_EQ(r.cost, 2.0);
  EXPECT_EQ(r.penalized, 2.0 + 10.0 * (0.25 + 4.0));
  EXPECT_EQ(r.constraints, c.constraints);
  EXPECT_TRUE(r.failed);
  EXPECT_EQ(r.reason, c.reason);
  // Means of two scenarios: to rounding of one addition and one division.
  EXPECT_DOUBLE_EQ(r.speed_rms, 0.2);
  EXPECT_DOUBLE_EQ(r.mean_speed, 1.0);
  EXPECT_DOUBLE_EQ(r.period, 0.4);
  EXPECT_DOUBLE_EQ(r.pitch_min, -0.1);
  EXPECT_DOUBLE_EQ(r.pitch_max, 0.2);
  EXPECT_DOUBLE_EQ(r.cost_of_transport, 3.0);
  EXPECT_DOUBLE_EQ(r.spectral_radius, 0.5);

  c.scenarios = {fell};
  const EvaluationRecord none = makeEvaluationRecord({0.5, 0.5}, c, 0.0);
  EXPECT_EQ(none.penalized, 2.0);
  EXPECT_TRUE(std::isnan(none.speed_rms));
  EXPECT_TRUE(std::isnan(none.spectral_radius));
}

TEST(StudyCheckpointTest, KeysAreTheExactBitsOfTheCandidate) {
  EXPECT_EQ(candidateKey({1.0}), "3ff0000000000000");
  EXPECT_EQ(candidateKey({0.0, 1.0}), "00000000000000003ff0000000000000");
  EXPECT_NE(candidateKey({-0.0}), candidateKey({0.0}));
  const double u = 0.3;
  EXPECT_NE(candidateKey({std::nextafter(u, 1.0)}), candidateKey({u}));
  EXPECT_EQ(speedKey(1.0), "1.0000");
  EXPECT_EQ(speedKey(-0.25), "-0.2500");

  StudyCheckpoint cp("unused.json", kHash, kModel, kModelHash);
  cp.add(speedKey(1.0), sampleRecord({u, 0.5}, false));
  EXPECT_NE(cp.find(speedKey(1.0), candidateKey({u, 0.5})), nullptr);
  EXPECT_EQ(cp.find(speedKey(1.0), candidateKey({std::nextafter(u, 0.0), 0.5})), nullptr)
      << "a candidate one ulp away is another candidate";
  EXPECT_EQ(cp.find(speedKey(0.5), candidateKey({u, 0.5})), nullptr) << "another speed";
  // Adding the same candidate again replaces it.
  EvaluationRecord again = sampleRecord({u, 0.5}, true);
  cp.add(speedKey(1.0), again);
  EXPECT_EQ(cp.size(), 1);
  EXPECT_TRUE(cp.find(speedKey(1.0), candidateKey({u, 0.5}))->failed);
}

TEST(StudyCheckpointTest, WhatIsSavedLoadsBackExactly) {
  ScratchDir dir("checkpoint-roundtrip");
  const std::string path = dir / "checkpoint.json";
  const std::vector<EvaluationRecord> at_1 = {sampleRecord({0.1, 0.2}, false),
                                              sampleRecord({1.0 / 3.0, 0.0}, true)};
  const EvaluationRecord at_half = sampleRecord({1.0, std::nextafter(0.5, 1.0)}, false);
  StudyCheckpoint written(path, kHash, kModel, kModelHash);
  for (const auto& r : at_1) written.add(speedKey(1.0), r);
  written.add(speedKey(0.5), at_half);
  written.save();
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(readFile(path).back(), '\n');

  StudyCheckpoint read(path, kHash, kModel, kModelHash);
  read.load();
  EXPECT_EQ(read.size(), 3);
  for (const auto& r : at_1) {
    const EvaluationRecord* got = read.find(speedKey(1.0), candidateKey(r.u));
    ASSERT_NE(got, nullptr);
    expectSameRecord(*got, r);
  }
  const EvaluationRecord* got = read.find(speedKey(0.5), candidateKey(at_half.u));
  ASSERT_NE(got, nullptr);
  expectSameRecord(*got, at_half);

  // Saved again, the loaded checkpoint is the same file to the byte.
  const std::string bytes = readFile(path);
  read.save();
  EXPECT_EQ(readFile(path), bytes);
}

TEST(StudyCheckpointTest, TheFileDoesNotDependOnTheOrderOfTheEvaluations) {
  // Threads finish candidates in any order; the checkpoint must not show it.
  ScratchDir dir("checkpoint-order");
  const std::vector<EvaluationRecord> records = {
      sampleRecord({0.9, 0.1}, false), sampleRecord({0.1, 0.9}, true),
      sampleRecord({0.5, 0.5}, false)};
  StudyCheckpoint forward(dir / "forward.json", kHash, kModel, kModelHash),
      backward(dir / "backward.json", kHash, kModel, kModelHash);
  for (size_t i = 0; i < records.size(); ++i) {
    forward.add(speedKey(1.0), records[i]);
    backward.add(speedKey(1.0), records[records.size() - 1 - i]);
  }
  forward.save();
  backward.save();
  EXPECT_EQ(readFile(dir / "forward.json"), readFile(dir / "backward.json"));
}

TEST(StudyCheckpointTest, LoadRefusesAMissingTruncatedForeignOrUnknownFileNamingIt) {
  ScratchDir dir("checkpoint-refusals");
  const std::string path = dir / "checkpoint.json";
  StudyCheckpoint cp(path, kHash, kModel, kModelHash);

  std::string msg = errorOf<StudyError>([&] { cp.load(); });
  EXPECT_EQ(msg, path + ": --resume given but there is no checkpoint to resume");

  StudyCheckpoint full(path, kHash, kModel, kModelHash);
  full.add(speedKey(1.0), sampleRecord({0.1, 0.2}, false));
  full.save();
  const std::string bytes = readFile(path);
  for (size_t keep : {size_t{0}, bytes.size() / 2, bytes.size() - 3}) {  // torn writes
    writeFile(path, bytes.substr(0, keep));
    msg = errorOf<StudyError>([&] { cp.load(); });
    EXPECT_EQ(msg.rfind(path + ": the checkpoint is not valid JSON (", 0), 0) << msg;
    EXPECT_NE(msg.find("); run with --fresh to start over"), std::string::npos) << msg;
  }

  StudyCheckpoint other_study(path, "0123456789abcdef", kModel, kModelHash);
  writeFile(path, bytes);
  msg = errorOf<StudyError>([&] { other_study.load(); });
  EXPECT_EQ(msg, path + ": the checkpoint belongs to a different version of the study (hash " +
                     kHash + ", this study 0123456789abcdef); run with --fresh to start over");

  // The same study, simulated with a model whose contents changed since
  // (same path, issue 18 finding 7), or a checkpoint that recorded none.
  StudyCheckpoint other_model(path, kHash, kModel, "1111111111111111");
  writeFile(path, bytes);
  msg = errorOf<StudyError>([&] { other_model.load(); });
  EXPECT_EQ(msg, path + ": the model models/probe.yaml changed since the checkpoint (its contents "
                        "hash to 1111111111111111, the checkpoint's evaluations were made with " +
                        kModelHash + "); run with --fresh to start over");
  EXPECT_EQ(other_model.size(), 0);
  json unrecorded = json::parse(bytes);
  unrecorded.erase("model_hash");
  writeFile(path, unrecorded.dump());
  msg = errorOf<StudyError>([&] { cp.load(); });
  EXPECT_NE(msg.find("were made with an unrecorded model"), std::string::npos) << msg;

  // Valid JSON, damaged inside: named, nothing kept.
  json damaged = json::parse(bytes);
  damaged["speeds"][speedKey(1.0)][0].erase("cost");
  writeFile(path, damaged.dump());
  msg = errorOf<StudyError>([&] { cp.load(); });
  EXPECT_EQ(msg.rfind(path + ": the checkpoint is damaged (", 0), 0) << msg;
  EXPECT_EQ(cp.size(), 0);

  writeFile(path, "{\"format\": \"hoptune-checkpoint-0\", \"study_hash\": \"" +
                      std::string(kHash) + "\", \"speeds\": {}}\n");
  msg = errorOf<StudyError>([&] { cp.load(); });
  EXPECT_EQ(msg, path + ": unknown checkpoint format; run with --fresh to start over");
  EXPECT_EQ(cp.size(), 0) << "a refused checkpoint adds nothing";
}

TEST(StudyCheckpointTest, TheHashKeepsWhatDecidesTheEvaluations) {
  const std::string base =
      "name: hash-probe\n"
      "parameters:\n"
      "  k_f: {lower: 0.03, upper: 0.12}\n"
      "scenario: {duration: 1.2, window: 2}\n"
      "algorithm: {name: neldermead, max_evaluations: 2}\n";
  auto hashOf = [&](const std::string& extra) {
    return checkpointHash(parseStudy(base + extra, "h.yaml", sourceResolver()));
  };
  const std::string plain = hashOf("");
  ASSERT_EQ(plain.size(), 16u);
  EXPECT_EQ(plain.find_first_not_of("0123456789abcdef"), std::string::npos) << plain;
  // Report-only: the description, the acceptance criteria, and (with no
  // stability weight or radius constraint) the whole stability section.
  EXPECT_EQ(hashOf("description: another\n"), plain);
  EXPECT_EQ(hashOf("acceptance: {speed_error_max: 0.05}\n"), plain);
  EXPECT_EQ(hashOf("stability: {accuracy: 1.0e-6, settle: 5, method: regression}\n"), plain);
  // What the evaluator reads changes it.
  EXPECT_NE(hashOf("ensemble: {members: 2}\n"), plain);
  EXPECT_NE(hashOf("objective: {pitch: 2}\n"), plain);
  // With a stability weight (or a radius constraint) the section's accuracy
  // and settling decide the radius term, so they change the hash; the
  // report's method still does not.
  const std::string weighted = hashOf("objective: {stability: 1}\n");
  EXPECT_NE(weighted, plain);
  EXPECT_NE(hashOf("objective: {stability: 1}\nstability: {accuracy: 1.0e-6}\n"), weighted);
  EXPECT_NE(hashOf("objective: {stability: 1}\nstability: {settle: 5}\n"), weighted);
  EXPECT_EQ(hashOf("objective: {stability: 1}\nstability: {method: regression}\n"), weighted);
  const std::string constrained = hashOf("constraints: {spectral_radius_max: 0.9}\n");
  EXPECT_NE(hashOf("constraints: {spectral_radius_max: 0.9}\nstability: {accuracy: 1.0e-6}\n"),
            constrained);
}

}  // namespace
}  // namespace hoptune::optimize
