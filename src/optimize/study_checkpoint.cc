#include "optimize/study_checkpoint.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/checksum.h"
#include "common/json_number.h"

namespace hoptune::optimize {
namespace {

using nlohmann::json;

constexpr char kFormat[] = "hoptune-checkpoint-2";

/// Σ max(g, 0)², the quadratic penalty of the constraint values `g`.
double penalty(const std::vector<double>& g) {
  double p = 0;
  for (double v : g) p += v > 0 ? v * v : 0;
  return p;
}

/// A number the checkpoint may hold as null (a NaN mean), as a double.

json toJson(const EvaluationRecord& r) {
  return {{"u", r.u},
          {"cost", r.cost},
          {"penalized", r.penalized},
          {"constraints", r.constraints},
          {"failed", r.failed},
          {"reason", r.reason},
          {"speed_rms", common::jsonNumber(r.speed_rms)},
          {"mean_speed", common::jsonNumber(r.mean_speed)},
          {"period", common::jsonNumber(r.period)},
          {"pitch_min", common::jsonNumber(r.pitch_min)},
          {"pitch_max", common::jsonNumber(r.pitch_max)},
          {"cost_of_transport", common::jsonNumber(r.cost_of_transport)},
          {"spectral_radius", common::jsonNumber(r.spectral_radius)}};
}

EvaluationRecord fromJson(const json& j) {
  EvaluationRecord r;
  r.u = j.at("u").get<std::vector<double>>();
  r.cost = j.at("cost").get<double>();
  r.penalized = j.at("penalized").get<double>();
  r.constraints = j.at("constraints").get<std::vector<double>>();
  r.failed = j.at("failed").get<bool>();
  r.reason = j.at("reason").get<std::string>();
  r.speed_rms = common::numberOrNaN(j.at("speed_rms"));
  r.mean_speed = common::numberOrNaN(j.at("mean_speed"));
  r.period = common::numberOrNaN(j.at("period"));
  r.pitch_min = common::numberOrNaN(j.at("pitch_min"));
  r.pitch_max = common::numberOrNaN(j.at("pitch_max"));
  r.cost_of_transport = common::numberOrNaN(j.at("cost_of_transport"));
  r.spectral_radius = common::numberOrNaN(j.at("spectral_radius"));
  return r;
}

}  // namespace

EvaluationRecord makeEvaluationRecord(const std::vector<double>& u, const CandidateScore& c,
                                      double penalty_weight) {
  EvaluationRecord r;
  r.u = u;
  r.cost = c.cost;
  r.constraints = c.constraints;
  r.penalized = c.cost + penalty_weight * penalty(c.constraints);
  r.failed = c.failed;
  r.reason = c.reason;
  double n = 0, rms = 0, sp = 0, per = 0, pmin = 0, pmax = 0, cot = 0, rho = 0;
  for (const auto& s : c.scenarios) {
    if (s.failed) continue;
    ++n;
    rms += s.terms.speed_rms;
    sp += s.metrics.mean_speed;
    per += s.metrics.mean_period;
    pmin += s.metrics.pitch_min;
    pmax += s.metrics.pitch_max;
    cot += s.terms.cost_of_transport;
    rho += s.terms.spectral_radius;
  }
  if (n > 0) {
    r.speed_rms = rms / n;
    r.mean_speed = sp / n;
    r.period = per / n;
    r.pitch_min = pmin / n;
    r.pitch_max = pmax / n;
    r.cost_of_transport = cot / n;
    r.spectral_radius = rho / n;
  }
  return r;
}

std::string candidateKey(const std::vector<double>& u) {
  std::string k;
  char b[17];
  for (double v : u) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(bits));
    k += b;
  }
  return k;
}

std::string speedKey(double speed) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", speed);
  return b;
}

std::string checkpointHash(const Study& study) {
  // The checkpoint belongs to what decides the evaluations: the resolved
  // study without its description and acceptance criteria, which only
  // `hoptune check` reads (acceptance is the last section of toYaml), and
  // without the report's stability method: the candidate evaluator's
  // stability term and constraint never use it (they always take the
  // Newton-free central-difference radius). When the evaluator computes no
  // radius at all (no stability weight, no radius constraint), the whole
  // stability section only shapes the best set's report, and the hash takes
  // its defaults instead, so a finished search can be re-reported with other
  // analysis settings (`--resume`). The Monte-Carlo basin likewise only
  // runs in the report phase.
  Study for_hash = study;
  if (!study.evaluatorUsesStability()) for_hash.stability = StabilitySpec{};
  for_hash.stability.method = StabilityMethod::kNewton;
  for_hash.basin = BasinSpec{};  // the basin only runs in the report phase
  const std::string hashed = toYaml(for_hash);
  std::string evaluated = hashed.substr(0, hashed.find("\nacceptance:\n"));
  evaluated.erase(evaluated.find("\ndescription: "),
                  evaluated.find('\n', evaluated.find("\ndescription: ") + 1) -
                      evaluated.find("\ndescription: "));
  return common::toHex64(common::fnv1a64(evaluated));
}

StudyCheckpoint::StudyCheckpoint(std::string path, std::string study_hash,
                                 std::string model_file, std::string model_hash)
    : path_(std::move(path)),
      hash_(std::move(study_hash)),
      model_file_(std::move(model_file)),
      model_hash_(std::move(model_hash)) {}

void StudyCheckpoint::load() {
  std::ifstream in(path_);
  if (!in) throw StudyError(path_ + ": --resume given but there is no checkpoint to resume");
  json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw StudyError(path_ + ": the checkpoint is not valid JSON (" + e.what() +
                     "); run with --fresh to start over");
  }
  if (j.value("format", "") != kFormat)
    throw StudyError(path_ + ": unknown checkpoint format; run with --fresh to start over");
  if (j.value("study_hash", "") != hash_)
    throw StudyError(path_ + ": the checkpoint belongs to a different version of the study "
                     "(hash " + j.value("study_hash", "") + ", this study " + hash_ +
                     "); run with --fresh to start over");
  // The study's hash names the model file, not its contents: an edited
  // model would otherwise reuse evaluations of the old one.
  const std::string model_hash = j.value("model_hash", "");
  if (model_hash != model_hash_)
    throw StudyError(path_ + ": the model " + model_file_ + " changed since the checkpoint (its "
                     "contents hash to " + model_hash_ + ", the checkpoint's evaluations were "
                     "made with " + (model_hash.empty() ? "an unrecorded model" : model_hash) +
                     "); run with --fresh to start over");
  // Read everything before keeping anything, so that a refused file adds
  // nothing.
  std::vector<std::pair<std::string, EvaluationRecord>> read;
  try {
    for (const auto& [speed_key, list] : j.at("speeds").items())
      for (const auto& e : list) read.emplace_back(speed_key, fromJson(e));
  } catch (const json::exception& e) {
    throw StudyError(path_ + ": the checkpoint is damaged (" + e.what() +
                     "); run with --fresh to start over");
  }
  for (const auto& [speed_key, record] : read) add(speed_key, record);
}

void StudyCheckpoint::save() const {
  json j;
  j["format"] = kFormat;
  j["study_hash"] = hash_;
  j["model_hash"] = model_hash_;
  j["speeds"] = json::object();
  for (const auto& [speed_key, m] : cache_) {
    json list = json::array();
    for (const auto& [_, r] : m) list.push_back(toJson(r));  // sorted by key: deterministic
    j["speeds"][speed_key] = list;
  }
  common::writeFileAtomic(path_, j.dump() + "\n");
}

const EvaluationRecord* StudyCheckpoint::find(const std::string& speed_key,
                                              const std::string& key) const {
  auto s = cache_.find(speed_key);
  if (s == cache_.end()) return nullptr;
  auto it = s->second.find(key);
  return it == s->second.end() ? nullptr : &it->second;
}

void StudyCheckpoint::add(const std::string& speed_key, const EvaluationRecord& record) {
  cache_[speed_key][candidateKey(record.u)] = record;
}

int StudyCheckpoint::size() const {
  int n = 0;
  for (const auto& [_, m] : cache_) n += static_cast<int>(m.size());
  return n;
}

}  // namespace hoptune::optimize
