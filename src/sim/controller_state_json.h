#pragma once
/// @file
/// The FSM controller's memory in a state file, so that a run restarted from
/// a saved state (for example the fixed point that `hoptune poincare`
/// writes) continues the same stride instead of restarting the controller.
///
/// A state file (saveStateJson(), format "hoptune-state-1") may carry an
/// optional "controller" object: every field of controller::FsmState and the
/// time of the controller's last 0.5 ms sample, so that the sample clock
/// keeps its phase. Files without it load as before and the controller
/// starts fresh.

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "controller/fsm_controller.h"

namespace hoptune::sim {

/// What a restarted run needs from the controller side.
struct ControllerSnapshot {
  controller::FsmState fsm;     ///< Every field of the controller's memory.
  double last_sample_time = 0;  ///< Time stamp of its last sample [s].
};

/// The "controller" object of a state file.
nlohmann::json controllerSnapshotJson(const ControllerSnapshot& snapshot);

/// Parses the "controller" object of the state file `path` (already read as
/// `root`); empty when the file has none. Throws std::runtime_error naming
/// the file and the key when the object is present but malformed.
std::optional<ControllerSnapshot> parseControllerSnapshot(const nlohmann::json& root,
                                                          const std::string& path);

/// Reads and parses the state file `path` (also what loadStateJson() reads).
/// Throws std::runtime_error naming the file if it cannot be opened or is not
/// JSON.
nlohmann::json readStateFileJson(const std::string& path);

/// Reads the state file `path` and returns its controller snapshot, if any.
std::optional<ControllerSnapshot> readControllerSnapshot(const std::string& path);

}  // namespace hoptune::sim
