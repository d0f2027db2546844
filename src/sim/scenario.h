#pragma once
/// @file
/// A scenario file: one open-loop simulation described as data (model,
/// duration, initial condition, current schedule, output folder), so that the
/// characteristic-dynamics studies of the paper's sections 3.3 and 4.1 live
/// under studies/ and are rerun by `hoptune simulate --scenario FILE`.

#include <stdexcept>
#include <string>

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

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads a scenario; unknown keys, missing required keys, wrong types and
/// out-of-range values throw ScenarioError naming the file and key.
Scenario loadScenario(const std::string& path);

}  // namespace hoptune::sim
