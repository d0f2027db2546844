#pragma once
// Subcommands of the `hoptune` program. Each registers its options on the
// CLI11 app and returns the callback's exit code through `exit_code`.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/model_params.h"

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
void addParamsCommand(CLI::App& app, int& exit_code);

/// The default model file, relative to the repository root.
inline constexpr const char* kDefaultModel = "studies/models/kenken.yaml";

/// A relative data path as given if it exists from the working directory,
/// otherwise the same path under the source tree this binary was built from,
/// so that `hoptune` works from any directory with its default files.
std::string resolveDataPath(const std::string& path);

/// The command line of this process, exactly as given (argv[0] included,
/// relative paths unresolved); main() records it before parsing.
void setCommandLine(int argc, char** argv);
const std::vector<std::string>& commandLine();

/// How an output was produced, merged into the record file of a run
/// (summary.json, sweep.json, stability.json) so that `hoptune check` can
/// re-run it: {"command": argv, "model_file": as given, "model_hash":
/// sim::modelHash(model), "git_revision": the source tree's revision}.
nlohmann::json provenanceJson(const std::string& model_file, const sim::ModelParams& model);

}  // namespace hoptune::app
