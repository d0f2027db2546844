#pragma once
/// @file
/// The checkpoint of a study run (`checkpoint.json` in its results folder):
/// every evaluation of every speed so far, keyed by the exact bits of the
/// candidate in the unit box, so that a resumed run answers each candidate
/// it already evaluated from the file instead of simulating it again
/// (study_runner.h describes the replay).
///
/// The file is JSON: {"format": "hoptune-checkpoint-2", "study_hash": <16 hex
/// digits of checkpointHash()>, "model_hash": <sim::modelHash of the model
/// file's contents>, "speeds": {"<speed %.4f>": [record, ...]}},
/// each speed's records sorted by candidate key, so that the same
/// evaluations always give the same bytes. It is rewritten atomically
/// (temporary file, then rename), so that a run killed at any moment leaves
/// the previous checkpoint or the new one, never a torn file.

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "optimize/candidate_evaluator.h"
#include "optimize/study.h"

namespace hoptune::optimize {

/// What a study's history and checkpoint keep of one evaluated candidate.
struct EvaluationRecord {
  std::vector<double> u;  ///< The candidate in the unit box [0, 1]^n.
  double cost = 0;        ///< CandidateScore::cost.
  double penalized = 0;   ///< cost + penalty_weight · Σ max(g, 0)².
  std::vector<double> constraints;  ///< CandidateScore::constraints.
  bool failed = false;
  std::string reason;     ///< Why it failed; empty otherwise.
  /// Means over the scenarios that did not fail (NaN if all failed): speed
  /// RMS error [m/s], mean speed [m/s], hop period [s], pitch min and max
  /// [rad], cost of transport [-] and spectral radius [-] (0 when the
  /// evaluator computes none).
  double speed_rms = NAN, mean_speed = NAN, period = NAN, pitch_min = NAN, pitch_max = NAN;
  double cost_of_transport = NAN, spectral_radius = NAN;
};

/// The record of candidate `u` scored `score`, its constraints penalized
/// with `penalty_weight` (AlgorithmSpec::penalty_weight).
EvaluationRecord makeEvaluationRecord(const std::vector<double>& u, const CandidateScore& score,
                                      double penalty_weight);

/// The checkpoint key of a candidate: the exact bits of each coordinate, as
/// 16 hex digits each.
std::string candidateKey(const std::vector<double>& u);

/// The checkpoint key of a desired speed [m/s] ("1.0000").
std::string speedKey(double speed);

/// The hash a study's checkpoint carries (16 hex digits): of what decides
/// its evaluations, so that a resume refuses another study's checkpoint but
/// not one whose description, acceptance or report-only settings changed
/// (the stability method always; the whole stability section when
/// !study.evaluatorUsesStability()).
std::string checkpointHash(const Study& study);

/// The evaluations of one run, in memory, and their file.
class StudyCheckpoint {
 public:
  /// A checkpoint at `path` for the study whose checkpointHash() is
  /// `study_hash`, simulated with the model file `model_file` whose contents
  /// hash (sim::modelHash) to `model_hash`; empty until load() or add().
  StudyCheckpoint(std::string path, std::string study_hash, std::string model_file,
                  std::string model_hash);

  /// Reads the file. Throws StudyError, naming the file and how to start
  /// over (--fresh), when it is missing, not JSON, of another format, of a
  /// study with another hash, of a model whose contents hash differently
  /// (the model file was edited since the evaluations were made), or
  /// damaged inside valid JSON.
  void load();
  /// Writes every evaluation to the file, atomically.
  void save() const;

  /// The evaluation of the candidate with key `key` (candidateKey()) at the
  /// speed with key `speed_key` (speedKey()), or nullptr.
  const EvaluationRecord* find(const std::string& speed_key, const std::string& key) const;
  /// Adds (or replaces) the evaluation of `record.u` at `speed_key`.
  void add(const std::string& speed_key, const EvaluationRecord& record);
  /// The number of evaluations over every speed.
  int size() const;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string hash_;
  std::string model_file_;
  std::string model_hash_;
  std::map<std::string, std::map<std::string, EvaluationRecord>> cache_;
};

}  // namespace hoptune::optimize
