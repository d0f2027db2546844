// `hoptune compare`: compare study results folders (algorithms on the same
// problem; tuned sets on a held-out ensemble).
#include <cstdio>
#include <memory>

#include "hoptune/commands.h"
#include "optimize/study_compare.h"

namespace hoptune::app {
namespace {

struct CompareArgs {
  std::vector<std::string> dirs;
  std::string held_out;
  std::string out = "out/compare";
  std::vector<int> marks{8, 16, 24, 32, 40};
};

int runCompare(const CompareArgs& a) {
  std::vector<std::string> dirs;
  for (const auto& d : a.dirs) dirs.push_back(resolveDataPath(d));
  const std::string text =
      a.held_out.empty()
          ? optimize::compareConvergence(dirs, a.marks, a.out)
          : optimize::compareHeldOut(a.held_out, dirs, a.out + ".md", resolveDataPath);
  std::printf("%s", text.c_str());
  std::printf("compare: wrote %s.md\n", a.out.c_str());
  return 0;
}

}  // namespace

void addCompareCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Compare study results: best cost against evaluations, or on a held-out ensemble");
  cmd->add_option("dirs", a->dirs, "Study results folders")->required();
  cmd->add_option("--held-out", a->held_out,
                  "Score each folder's best set on this study file's held_out ensemble");
  cmd->add_option("--out", a->out, "Output path without extension (.md, .png, .dat)")
      ->capture_default_str();
  cmd->add_option("--marks", a->marks, "Evaluation counts of the table's columns");
  cmd->callback([a, &exit_code] { exit_code = runCompare(*a); });
}

}  // namespace hoptune::app
