// `hoptune study`: run an optimization study (studies/*.yaml) and write its
// results folder.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include <omp.h>

#include "common/json_number.h"
#include "common/progress.h"
#include "hoptune/cli_range.h"
#include "hoptune/commands.h"
#include "optimize/study.h"
#include "optimize/study_reports.h"
#include "optimize/study_runner.h"
#include "parallel/cluster.h"
#include "parallel/rank_folder.h"

namespace hoptune::app {
namespace {

struct StudyArgs {
  std::string file;
  std::string out;
  bool resume = false;
  bool fresh = false;
  bool no_stability = false;
  bool quiet = false;
  bool report_only = false;
  std::vector<double> speeds;
  int threads = 0;
};

int runStudyCommand(const StudyArgs& a) {
  common::installStopHandler();
  const optimize::Study study = optimize::loadStudy(resolveDataPath(a.file), resolveDataPath);
  if (a.threads > 0) omp_set_num_threads(a.threads);
  optimize::StudyRunOptions opt;
  const std::string out_dir = a.out.empty() ? "results/" + study.name : a.out;
  // Under mpirun rank 0 writes `out`; the other ranks run into a scratch
  // copy of it (parallel/rank_folder.h).
  const parallel::RankFolder folder(out_dir);
  opt.out = folder.path();
  parallel::setFaultNote("every completed evaluation is in " + out_dir +
                         "/checkpoint.json: continue with `hoptune study " + a.file + " --out " +
                         out_dir + " --resume`, under mpirun with any number of ranks or without");
  opt.resume = a.resume;
  opt.fresh = a.fresh;
  opt.report_stability = !a.no_stability;
  opt.report_only = a.report_only;
  opt.report_speeds = a.speeds;
  opt.progress = !a.quiet && parallel::rank() == 0;
  opt.resolve = resolveDataPath;
  opt.git_revision = optimize::gitRevision(HOPTUNE_SOURCE_DIR);
  if (a.report_only)
    std::fprintf(stderr, "study %s: re-reporting the search in %s (%s), %d thread(s)\n",
                 study.name.c_str(), opt.out.c_str(),
                 a.speeds.empty() ? "every speed" : "the speeds given", omp_get_max_threads());
  else
    std::fprintf(stderr, "study %s: %s, %d evaluations per speed, %zu speed(s), %d thread(s)%s -> %s\n",
                 study.name.c_str(), study.algorithm.name.c_str(), study.algorithm.max_evaluations,
                 study.speeds.size(), omp_get_max_threads(),
                 parallel::size() > 1
                     ? (" on each of " + std::to_string(parallel::size()) + " MPI ranks").c_str()
                     : "",
                 out_dir.c_str());
  const optimize::StudyOutcome out = optimize::runStudy(study, opt);
  for (const auto& s : out.speeds) {
    // Both figures, labelled: the progress line ranks by the penalized cost.
    const double penalized = s.summary.contains("best") && s.summary["best"].contains("penalized")
                                 ? common::numberOrNaN(s.summary["best"]["penalized"])
                                 : NAN;
    std::printf("study %s: v = %.2f m/s: best cost %.5g (penalized %.5g) after %d evaluations "
                "(%d failed; %s)\n",
                study.name.c_str(), s.speed, s.best.cost, penalized, s.evaluations, s.failed,
                s.stop_reason.c_str());
    if (const std::string note = optimize::infeasibleNote(s.summary); !note.empty())
      std::printf("study %s: v = %.2f m/s: WARNING: %s\n", study.name.c_str(), s.speed,
                  note.c_str());
  }
  // One speed: the comparison of the start set and the tuned set, as the
  // reader would want to see it first (comparison.md has it all).
  if (out.speeds.size() == 1) {
    std::ifstream md(opt.out + "/comparison.md");
    std::string line;
    bool shown = false;
    while (md && std::getline(md, line)) {
      if (line.rfind("## ", 0) == 0) break;
      if (line.rfind("|", 0) == 0 || line.rfind("The tuned set ", 0) == 0) {
        if (!shown) std::printf("\n");
        std::printf("%s\n", line.c_str());
        shown = true;
      }
    }
    if (shown) std::printf("\n");
  }
  std::printf("study %s: results in %s\n", study.name.c_str(), out_dir.c_str());
  return 0;
}

}  // namespace

void addStudyCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<StudyArgs>();
  CLI::App* cmd = app.add_subcommand("study", "Run an optimization study over FSM parameters");
  cmd->add_option("study", a->file, "Study YAML file (studies/*.yaml)")->required();
  cmd->add_option("--out", a->out, "Results folder (default results/<study name>)");
  cmd->add_flag("--resume", a->resume, "Continue from the folder's checkpoint.json");
  cmd->add_flag("--fresh", a->fresh, "Discard an existing checkpoint and start over");
  cmd->add_flag("--no-stability", a->no_stability, "Skip the Poincaré report of the best sets");
  cmd->add_flag("--quiet", a->quiet, "No progress line");
  CLI::Option* report = cmd->add_flag(
      "--report-only", a->report_only,
      "Redo the reports of the search already in --out (same search settings and model), "
      "e.g. after a report setting changed; the search's files are kept");
  cmd->add_option("--speed", a->speeds, "With --report-only: re-report only these speeds [m/s]")
      ->check(desiredSpeed())
      ->needs(report);
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(wholeIn(1, 256, "threads"));
  cmd->callback([a, &exit_code] { exit_code = runStudyCommand(*a); });
}

}  // namespace hoptune::app
