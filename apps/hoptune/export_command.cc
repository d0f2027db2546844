// `hoptune export`: a study result or a parameter file → a hardware
// parameter file for hoptune-controller (src/sim/hardware_export.h).
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "robot/hardware_params.h"
#include "hoptune/cli_range.h"
#include "hoptune/commands.h"
#include "sim/hardware_export.h"
#include "common/process.h"

namespace hoptune::app {
namespace {

struct ExportArgs {
  std::string params_file;
  std::string study_dir;
  std::string model_file;
  std::string git_revision;
  double speed = 0.0;
  bool have_speed = false;
  bool retarget = false;
  std::string out;
  std::string robot_limits;
};

// `git describe` of the source tree this binary was built from, or empty.
std::string sourceRevision() {
  common::ProgramRun git;
  git.argv = {"git", "-C", HOPTUNE_SOURCE_DIR, "describe", "--always", "--dirty", "--abbrev=40"};
  const auto out = common::captureProgram(git);
  if (!out) return "";
  std::string text = *out;
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

int runExportRobotLimits(const ExportArgs& a) {
  const std::string model = a.model_file.empty() ? kDefaultModel : a.model_file;
  sim::exportRobotLimits(model, a.robot_limits, resolveDataPath);
  std::printf("export: wrote %s (the robot limits of %s)\n", a.robot_limits.c_str(),
              model.c_str());
  return 0;
}

int runExport(const ExportArgs& a) {
  sim::ExportRequest request;
  request.params_file = a.params_file;
  request.study_dir = a.study_dir;
  request.model_file = a.model_file;
  request.git_revision = a.git_revision.empty() ? sourceRevision() : a.git_revision;
  if (a.have_speed) request.speed = a.speed;
  request.retarget = a.retarget;
  request.resolve = resolveDataPath;
  const robot::HardwareParams hw = sim::exportHardwareParams(request, a.out);
  std::printf("export: wrote %s (schema %d, robot %s, model %s hash %s, source %s, revision %s)\n",
              a.out.c_str(), hw.schema_version, hw.robot_model.c_str(), hw.model_file.c_str(),
              hw.model_hash.c_str(), hw.source_study.c_str(), hw.git_revision.c_str());
  return 0;
}

}  // namespace

void addExportCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Validate a parameter set against the hardware limits and write a hardware "
      "parameter file for hoptune-controller");
  auto* params = cmd->add_option("--params", args->params_file, "FSM parameter YAML to export");
  auto* study = cmd->add_option("--study", args->study_dir,
                                "Study folder with best_params.yaml and study_info.json");
  params->excludes(study);
  cmd->add_option(
      "--model", args->model_file,
      std::string("Model YAML the tuning used (default: the study's, else ") + kDefaultModel + ")");
  auto* speed =
      cmd->add_option("--speed", args->speed, "Desired forward speed, overrides xdot_d [m/s]")
          ->check(desiredSpeed());
  cmd->add_flag("--retarget", args->retarget,
                "With --study and --speed: export the set for a speed other than the one it "
                "was tuned for (refused without it)")
      ->needs(speed);
  auto* revision = cmd->add_option("--git-revision", args->git_revision,
                  "Revision to record when no study_info.json gives one (default: git describe "
                  "of the source tree)");
  auto* out = cmd->add_option("--out", args->out, "Hardware parameter file to write");
  auto* robot_limits = cmd->add_option(
      "--robot-limits", args->robot_limits,
      "Write the robot limits file of --model instead (the robot's own copy of its limits, "
      "for hoptune-controller --limits; config/kenken_robot_limits.yaml is Kenken's)");
  robot_limits->excludes(params)->excludes(study)->excludes(out)->excludes(speed)->excludes(
      revision);
  cmd->callback([args, cmd, &exit_code] {
    if (!args->robot_limits.empty()) {
      exit_code = runExportRobotLimits(*args);
      return;
    }
    if (args->out.empty()) throw CLI::RequiredError("--out");
    if (args->params_file.empty() && args->study_dir.empty()) {
      throw CLI::ValidationError("--params/--study", "give a parameter file or a study folder");
    }
    args->have_speed = cmd->count("--speed") > 0;
    exit_code = runExport(*args);
  });
}

}  // namespace hoptune::app
