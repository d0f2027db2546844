// `hoptune check`: re-simulate committed study results and verify their
// acceptance criteria and recorded numbers.
#include <cstdio>
#include <memory>

#include "hoptune/commands.h"
#include "optimize/study_check.h"
#include "sim/atomic_file.h"

namespace hoptune::app {
namespace {

struct CheckArgs {
  std::vector<std::string> dirs;
  bool no_stability = false;
  std::string report;
};

int runCheck(const CheckArgs& a) {
  std::vector<std::string> dirs;
  for (const auto& d : (a.dirs.empty() ? std::vector<std::string>{"results"} : a.dirs)) {
    const std::string r = resolveDataPath(d);
    auto found = optimize::findStudyResults(r);
    if (found.empty()) {
      std::fprintf(stderr, "check: no study results (a folder with study.yaml) under '%s'\n",
                   d.c_str());
      return 2;
    }
    dirs.insert(dirs.end(), found.begin(), found.end());
  }
  optimize::CheckReport all;
  optimize::CheckOptions opt;
  opt.stability = !a.no_stability;
  opt.resolve = resolveDataPath;
  for (const auto& d : dirs) {
    const optimize::CheckReport r = optimize::checkStudyResults(d, opt);
    all.rows.insert(all.rows.end(), r.rows.begin(), r.rows.end());
    std::fprintf(stderr, "check %s: %s\n", d.c_str(),
                 r.pass() ? "pass" : (std::to_string(r.failures()) + " failure(s)").c_str());
  }
  const std::string table = all.table();
  std::printf("%s", table.c_str());
  if (!a.report.empty()) sim::writeFileAtomic(a.report, table);
  std::printf("check: %zu study folder(s), %zu checks, %d failed\n", dirs.size(), all.rows.size(),
              all.failures());
  return all.pass() ? 0 : 1;
}

}  // namespace

void addCheckCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Re-simulate committed study results and verify their acceptance criteria");
  cmd->add_option("dirs", a->dirs, "Results folders or roots to search (default: results)");
  cmd->add_flag("--no-stability", a->no_stability, "Skip the spectral-radius checks");
  cmd->add_option("--report", a->report, "Also write the table to this Markdown file");
  cmd->callback([a, &exit_code] { exit_code = runCheck(*a); });
}

}  // namespace hoptune::app
