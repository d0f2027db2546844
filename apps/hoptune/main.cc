// hoptune: gait design and tuning for Kenken, the hydraulic one-legged hopper.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include "common/progress.h"
#include "hoptune/cli_range.h"
#include "hoptune/commands.h"
#include "optimize/study_runner.h"
#include "parallel/cluster.h"
#include "sim/build_info.h"

namespace hoptune::app {

std::string resolveDataPath(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute() || fs::exists(path)) return path;
  const fs::path in_tree = fs::path(HOPTUNE_SOURCE_DIR) / path;
  return fs::exists(in_tree) ? in_tree.string() : path;
}

namespace {
std::vector<std::string>& commandLineStore() {
  static std::vector<std::string> argv;
  return argv;
}
}  // namespace

void setCommandLine(int argc, char** argv) {
  commandLineStore().assign(argv, argv + argc);
}

const std::vector<std::string>& commandLine() { return commandLineStore(); }

nlohmann::json provenanceJson(const std::string& model_file, const sim::ModelParams& model) {
  return {{"command", commandLine()},
          {"model_file", model_file},
          {"model_hash", sim::modelHash(model)},
          {"git_revision", optimize::gitRevision(HOPTUNE_SOURCE_DIR)}};
}

}  // namespace hoptune::app

namespace {

/// Ends a run on several MPI ranks whose command failed on this rank
/// (parallel/cluster.h). The ranks take the same path, so an error of the
/// inputs is usually met on every rank: the others wait a moment so that
/// rank 0's message is the one printed.
[[noreturn]] void abortRanks(const std::string& message, int exit_code) {
  if (hoptune::parallel::rank() != 0) std::this_thread::sleep_for(std::chrono::seconds(2));
  hoptune::parallel::abortRun(message, exit_code);
}

int runCommand(int argc, char** argv) {
  CLI::App app{"hoptune: simulate, analyse and tune Kenken's hopping gait"};
  app.require_subcommand(1);
  app.set_version_flag("--version", [] {
    return std::string("hoptune " HOPTUNE_VERSION "\nSimbody: ") +
           hoptune::sim::simbodyBuildDescription() +
           "\nSimbody loaded: " + hoptune::sim::simbodyLoadedLibrary() +
           "\nMPI: " + (hoptune::parallel::builtWithMpi() ? "yes (mpirun -np N hoptune ...)" : "no");
  });
  hoptune::app::setCommandLine(argc, argv);
  int exit_code = 0;
  hoptune::app::addSimulateCommand(app, exit_code);
  hoptune::app::addExportCommand(app, exit_code);
  hoptune::app::addActuatorCommand(app, exit_code);
  hoptune::app::addBenchCommand(app, exit_code);
  hoptune::app::addSweepCommand(app, exit_code);
  hoptune::app::addPoincareCommand(app, exit_code);
  hoptune::app::addStudyCommand(app, exit_code);
  hoptune::app::addCheckCommand(app, exit_code);
  hoptune::app::addCompareCommand(app, exit_code);
  hoptune::app::addParamsCommand(app, exit_code);
  const bool ranks = hoptune::parallel::size() > 1;
  if (ranks) {
    // The commands whose batches are shared out; any other would run whole
    // on every rank, each writing the same files.
    std::string command;
    for (int i = 1; i < argc && command.empty(); ++i)
      if (argv[i][0] != '-') command = argv[i];
    if (!command.empty() && command != "study" && command != "check" && command != "poincare")
      abortRanks("'" + command + "' does not run under mpirun (" +
                     std::to_string(hoptune::parallel::size()) +
                     " ranks): only study, check and poincare do; run it as one process",
                 2);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 2, as the README
    // documents (CLI11's own codes are 105, 106, 109, ...).
    if (app.exit(e) == 0) return 0;
    std::cerr << hoptune::app::usageHint(app, std::vector<std::string>(argv + 1, argv + argc));
    return 2;
  } catch (const hoptune::common::StopRequested& e) {
    if (ranks) abortRanks(std::string("stopped: ") + e.what(), hoptune::common::stopExitCode());
    std::cerr << "hoptune: stopped: " << e.what() << "\n";
    return hoptune::common::stopExitCode();
  } catch (const std::exception& e) {
    if (ranks) abortRanks(e.what(), 2);
    std::cerr << "hoptune: error: " << e.what() << "\n";
    return 2;
  }
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun every rank runs the command; the batches are shared out
  // (parallel/cluster.h, docs/cluster.md).
  try {
    hoptune::parallel::start(&argc, &argv);
  } catch (const std::exception& e) {
    std::cerr << "hoptune: error: " << e.what() << "\n";
    return 2;
  }
  const int exit_code = runCommand(argc, argv);
  hoptune::parallel::finish();
  return exit_code;
}
