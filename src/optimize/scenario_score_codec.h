#pragma once
/// @file
/// The lossless byte form of one scored (candidate, scenario) pair, as the
/// candidate evaluator sends it between MPI ranks (parallel/cluster.h):
/// every field of ScenarioScore, its Terms and its GaitMetrics, doubles as
/// their exact bits, so that a pair scored on another rank is the pair
/// scored here, bit for bit. A new field of those structs must be added
/// here too; scenario_score_codec.cc refuses to compile until it is (the
/// sizes are checked), because a field left out would differ between a
/// one-process run and a distributed one.

#include <string>

#include "optimize/candidate_evaluator.h"

namespace hoptune::optimize {

std::string encodeScenarioScore(const ScenarioScore& score);
/// Throws parallel::ByteCodecError for bytes that are not one encoded score.
ScenarioScore decodeScenarioScore(const std::string& bytes);

}  // namespace hoptune::optimize
