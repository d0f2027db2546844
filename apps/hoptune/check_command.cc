// `hoptune check`: re-simulate committed study results and verify their
// acceptance criteria and recorded numbers; re-run recorded runs (simulate,
// actuator, sweep, poincare outputs) and compare their numbers.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "hoptune/cli_range.h"
#include "hoptune/commands.h"
#include "parallel/rank_folder.h"
#include "optimize/run_check.h"
#include "optimize/study_check.h"
#include "common/atomic_file.h"

namespace hoptune::app {
namespace {

struct CheckArgs {
  std::vector<std::string> dirs;
  bool no_stability = false;
  std::string report;
  std::vector<double> speeds;
  std::string shard;  ///< "K/N", 1-based.
};

// Parses "K/N" (1 <= K <= N) into a 0-based index and a count.
bool parseShard(const std::string& s, int& index, int& count) {
  int k = 0, n = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%d/%d%c", &k, &n, &tail) != 2 || n < 1 || k < 1 || k > n)
    return false;
  index = k - 1;
  count = n;
  return true;
}

// This program's own binary, which re-runs the recorded commands.
std::string selfBinary() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec && !self.empty()) return self.string();
  return commandLine().empty() ? std::string() : commandLine().front();
}

int runCheck(const CheckArgs& a) {
  std::vector<std::string> dirs;
  for (const auto& d : (a.dirs.empty() ? std::vector<std::string>{"results"} : a.dirs)) {
    const std::string r = resolveDataPath(d);
    auto found = optimize::findCheckFolders(r);
    if (found.empty()) {
      std::fprintf(stderr,
                   "check: nothing to check under '%s': no study results (a folder with "
                   "study.yaml) and no recorded run (summary.json, sweep.json or stability.json)\n",
                   d.c_str());
      return 2;
    }
    dirs.insert(dirs.end(), found.begin(), found.end());
  }
  optimize::CheckOptions opt;
  opt.stability = !a.no_stability;
  opt.resolve = resolveDataPath;
  opt.hoptune_binary = selfBinary();
  opt.default_model = kDefaultModel;
  // A shard checks its share of the (folder, speed) items: per folder, the
  // speeds assigned to it; a folder none of whose items it holds is skipped.
  std::vector<std::pair<std::string, std::vector<double>>> work;
  if (!a.shard.empty()) {
    int index = 0, count = 1;
    if (!parseShard(a.shard, index, count)) {
      std::fprintf(stderr, "check: --shard '%s': expected K/N with 1 <= K <= N, e.g. 2/4\n",
                   a.shard.c_str());
      return 2;
    }
    const auto items = optimize::checkShard(dirs, index, count, resolveDataPath);
    for (const auto& it : items) {
      if (work.empty() || work.back().first != it.dir) work.push_back({it.dir, {}});
      if (!std::isnan(it.speed)) work.back().second.push_back(it.speed);
    }
    std::fprintf(stderr, "check: shard %s holds %zu of the items (folder, speed) in %zu folder(s)\n",
                 a.shard.c_str(), items.size(), work.size());
  } else {
    for (const auto& d : dirs) work.push_back({d, a.speeds});
  }
  optimize::CheckReport all;
  size_t runs = 0;
  for (const auto& [d, speeds] : work) {
    opt.speeds = speeds;  // a recorded run is one item, checked in full
    const bool recorded = !optimize::recordFileOf(d).empty();
    runs += recorded ? 1 : 0;
    const optimize::CheckReport r =
        recorded ? optimize::checkRecordedRun(d, opt) : optimize::checkStudyResults(d, opt);
    all.rows.insert(all.rows.end(), r.rows.begin(), r.rows.end());
    const std::string warned =
        r.warnings() > 0 ? " (" + std::to_string(r.warnings()) + " warning(s): see 'warn' rows)" : "";
    std::fprintf(stderr, "check %s: %s%s\n", d.c_str(),
                 r.pass() ? "pass" : (std::to_string(r.failures()) + " failure(s)").c_str(),
                 warned.c_str());
  }
  const std::string table = all.table();
  std::printf("%s", table.c_str());
  if (!a.report.empty()) {
    // Under mpirun only rank 0 writes the report (parallel/rank_folder.h).
    const parallel::RankFolder report(a.report, true);
    common::writeFileAtomic(report.path(), table);
  }
  std::printf("check: %zu study folder(s), %zu recorded run(s), %zu checks, %d failed, %d warning(s)\n",
              work.size() - runs, runs, all.rows.size(), all.failures(), all.warnings());
  return all.pass() ? 0 : 1;
}

}  // namespace

void addCheckCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Re-simulate committed study results and verify their acceptance criteria; re-run "
      "recorded simulate/actuator/sweep/poincare outputs and compare their numbers");
  cmd->add_option("dirs", a->dirs,
                  "Results folders or roots to search (default: results): study folders "
                  "(study.yaml) and recorded runs (summary.json, sweep.json, stability.json)");
  cmd->add_flag("--no-stability", a->no_stability, "Skip the spectral-radius checks");
  cmd->add_option("--report", a->report, "Also write the table to this Markdown file");
  CLI::Option* speed = cmd->add_option(
      "--speed", a->speeds,
      "Check only these desired speeds of each study (m/s, as in study.yaml); recorded runs "
      "are checked in full")
      ->check(desiredSpeed());
  cmd->add_option("--shard", a->shard,
                  "Check share K of N of every (folder, speed) item, e.g. 2/4: CI runs N "
                  "shards in parallel, which together check everything once")
      ->excludes(speed);
  cmd->callback([a, &exit_code] { exit_code = runCheck(*a); });
}

}  // namespace hoptune::app
