#pragma once
/// @file
/// A scenario file: one open-loop simulation described as data (model,
/// duration, initial condition, current schedule, output folder), so that the
/// characteristic-dynamics studies of the paper's sections 3.3 and 4.1 live
/// under studies/ and are rerun by `hoptune simulate --scenario FILE`. An
/// optional `disturbances` list adds pushes and ground steps to the run
/// (sim/disturbance.h; readDisturbances).

#include <string>

#include "common/yaml_reader.h"
#include "sim/input_schedule.h"
#include "sim/simulation.h"

namespace hoptune::sim {

struct Scenario {
  std::string title;
  std::string model = "studies/models/kenken.yaml";
  std::string output;               ///< Output folder, required.
  RunOptions run;
  ChannelSchedule hip, knee;
  std::string csv;                  ///< Table schedule instead of hip/knee when set.
  std::string input_kind = "zero";  ///< For the summary.
  /// Times [s] of the stick-figure strip; empty for none.
  std::vector<double> snapshots;
};

/// A scenario file that cannot be used; what() names the file, the key path,
/// the value and the valid range (common/yaml_reader.h).
class ScenarioError : public common::InputError {
 public:
  using common::InputError::InputError;
};

/// Reads a scenario with the strict reader of common/yaml_reader.h: unknown,
/// duplicate and missing required keys, wrong types, numbers that are not
/// plain and out-of-range values throw ScenarioError.
Scenario loadScenario(const std::string& path);

}  // namespace hoptune::sim
