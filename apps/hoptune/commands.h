#pragma once
// Subcommands of the `hoptune` program. Each registers its options on the
// CLI11 app and returns the callback's exit code through `exit_code`.

#include <CLI/CLI.hpp>
#include <string>

namespace hoptune::app {

void addSimulateCommand(CLI::App& app, int& exit_code);
void addExportCommand(CLI::App& app, int& exit_code);
void addActuatorCommand(CLI::App& app, int& exit_code);
void addBenchCommand(CLI::App& app, int& exit_code);
void addSweepCommand(CLI::App& app, int& exit_code);
void addPoincareCommand(CLI::App& app, int& exit_code);
void addStudyCommand(CLI::App& app, int& exit_code);
void addCheckCommand(CLI::App& app, int& exit_code);
void addCompareCommand(CLI::App& app, int& exit_code);

/// The default model file, relative to the repository root.
inline constexpr const char* kDefaultModel = "studies/models/kenken.yaml";

/// A relative data path as given if it exists from the working directory,
/// otherwise the same path under the source tree this binary was built from,
/// so that `hoptune` works from any directory with its default files.
std::string resolveDataPath(const std::string& path);

}  // namespace hoptune::app
