#include "optimize/study_runner.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <utility>

#include "common/atomic_file.h"
#include "common/gnuplot.h"
#include "common/json_number.h"
#include "common/process.h"
#include "common/progress.h"
#include "common/text.h"
#include "optimize/gait_basin.h"
#include "optimize/gait_stability.h"
#include "optimize/study_acceptance.h"
#include "optimize/study_checkpoint.h"
#include "optimize/study_reports.h"
#include "optimize/study_search.h"
#include "parallel/cluster.h"

namespace hoptune::optimize {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

const controller::FsmParamField& field(const std::string& key) {
  if (const auto* f = controller::findFsmParamField(key)) return *f;
  throw StudyError("unknown FSM parameter '" + key + "'");
}


/// What every step of a run shares: the study and the options, the model
/// and the start set they name, and the results folder's study_info.json.
struct StudyRun {
  const Study& study;
  const StudyRunOptions& opt;
  sim::ModelParams model;
  controller::FsmParams start;
  bool library = false;  ///< Several speeds: each in its own folder.
  json info;             ///< study_info.json.

  /// The folder of `speed`'s results.
  std::string speedDir(double speed) const {
    return library ? opt.out + "/" + speedDirName(speed) : opt.out;
  }
};

/// A speed's search as its reports need it: its outcome (`summary` holding
/// the search's part of summary.json) and its best set.
struct SearchedSpeed {
  SpeedOutcome outcome;
  controller::FsmParams best_params;
};

/// Where each speed's search starts: the study's initial values or, in a
/// library with warm_start, the best set of the speed tuned before it that
/// is nearest to it (the earlier-tuned one on a tie). For an ascending list
/// that is the previous speed; a list that starts in the middle
/// ([1.0, 1.25, 0.75, ...]) grows the library outward both ways.
class WarmStart {
 public:
  WarmStart(const Study& study, const std::function<std::string(const std::string&)>& resolve)
      : warm_(study.speeds.size() > 1 && study.warm_start) {
    for (const auto& p : study.parameters) initial_.push_back(p.initial);
    // scenario.start_library: checked when the study was read.
    if (!study.start_library.empty())
      for (double v : study.speeds) {
        const std::string path =
            study.start_library + "/" + speedDirName(v) + "/best_params.yaml";
        library_.emplace_back(v, tunedValues(study, controller::readFsmParams(
                                                        resolve ? resolve(path) : path)));
      }
  }
  /// The start values (physical) of `speed`'s search.
  const std::vector<double>& valuesFor(double speed) const {
    for (const auto& [v, values] : library_)
      if (std::abs(v - speed) <= 1e-9) return values;
    const std::vector<double>* nearest = &initial_;
    if (!warm_) return *nearest;
    double d_min = INFINITY;
    for (const auto& [v, values] : tuned_)
      if (std::abs(v - speed) < d_min) {
        d_min = std::abs(v - speed);
        nearest = &values;
      }
    return *nearest;
  }
  /// Records the best values found at `speed`.
  void add(double speed, std::vector<double> best_values) {
    tuned_.emplace_back(speed, std::move(best_values));
  }

 private:
  bool warm_;
  std::vector<double> initial_;
  std::vector<std::pair<double, std::vector<double>>> tuned_;
  std::vector<std::pair<double, std::vector<double>>> library_;  ///< start_library's values
};

/// Report-only: whether `speed` is re-reported (every speed when none is named).
bool reReported(const StudyRunOptions& opt, double speed) {
  return opt.report_speeds.empty() ||
         std::any_of(opt.report_speeds.begin(), opt.report_speeds.end(),
                     [speed](double v) { return std::abs(v - speed) < 1e-9; });
}

/// Report-only: a speed's outcome as its search recorded it in summary.json.
SpeedOutcome previousOutcome(const Study& study, const std::string& dir, double speed) {
  const std::string path = dir + "/summary.json";
  std::ifstream in(path);
  if (!in) throw StudyError("--report-only: " + path + ": cannot open (no finished search here)");
  SpeedOutcome so;
  try {
    in >> so.summary;
    so.speed = speed;
    so.evaluations = so.summary.at("evaluations").get<int>();
    so.failed = so.summary.at("failed_evaluations").get<int>();
    so.stop_reason = so.summary.at("stop_reason").get<std::string>();
    so.best.cost = common::numberOrNaN(so.summary.at("best").at("cost"));
    so.summary.at("best").at("eval").get<int>();
    so.summary.at("start").at("penalized");
    for (const auto& p : study.parameters)
      so.best_values.push_back(so.summary.at("best").at("values").at(p.key).get<double>());
  } catch (const std::exception& e) {
    throw StudyError("--report-only: " + path + ": not a finished search's summary (" + e.what() +
                     ")");
  }
  return so;
}

/// Report-only: the speed's best_params.yaml, which must be the recorded best
/// (an edited set would be reported as the search's result).
controller::FsmParams previousBest(const Study& study, const std::string& dir, const json& summary) {
  const std::string path = dir + "/best_params.yaml";
  const controller::FsmParams p = controller::readFsmParams(path);
  const std::string diff = recordedBestDifference(study, summary, p);
  if (!diff.empty())
    throw StudyError("--report-only: " + path + ": " + diff +
                     " is not the value summary.json records for the search's best");
  return p;
}

/// Draws `figure` into `dir` (PNG and SVG beside its .gp and .dat); says on
/// stderr why it was not drawn if it fails.
void plot(const common::Figure& figure, const std::string& dir) {
  if (figure.body.empty()) return;  // nothing to draw (a library without tuned keys)
  const std::string err = common::writeFigure(figure, dir);
  if (!err.empty()) std::fprintf(stderr, "study: %s plot: %s\n", figure.stem.c_str(), err.c_str());
}

/// Report-only: refuses, before anything is written, a study that searches
/// differently from the one in the results folder or on another model, an
/// unknown --speed, and any speed whose record or re-reported best set is
/// not the search's. Returns the folder's study_info.json.
json checkReportOnly(const StudyRun& run) {
  const Study& study = run.study;
  const StudyRunOptions& opt = run.opt;
  if (opt.resume || opt.fresh)
    throw StudyError("--report-only re-reports the search in " + opt.out +
                     "; it cannot be combined with --resume or --fresh");
  Study previous;
  json previous_info;
  try {
    previous = loadStudy(opt.out + "/study.yaml", opt.resolve);
    std::ifstream in(opt.out + "/study_info.json");
    if (!in) throw StudyError(opt.out + "/study_info.json: cannot open");
    in >> previous_info;
  } catch (const std::exception& e) {
    throw StudyError("--report-only needs the results of a finished run in " + opt.out + ": " +
                     e.what());
  }
  if (checkpointHash(previous) != checkpointHash(study))
    throw StudyError("--report-only: " + study.file + " searches differently from " + opt.out +
                     "/study.yaml (search hash " + checkpointHash(study) + " against " +
                     checkpointHash(previous) +
                     "): only report, acceptance and description settings may differ; run the "
                     "study to get results for this search");
  const std::string model_hash = sim::modelHash(run.model);
  if (previous_info.value("model_hash", "") != model_hash)
    throw StudyError("--report-only: the model " + study.model_file + " hashes to " + model_hash +
                     ", but the search in " + opt.out + " used " +
                     previous_info.value("model_hash", "") + "; run the study again");
  for (double v : opt.report_speeds)
    if (!findStudySpeed(study, v))
      throw StudyError("--speed " + common::tableNumber(v) +
                       ": not a speed of the study (its speeds: " + studySpeedList(study) + ")");
  // Every speed's record, and each re-reported best set, is read once here
  // so that a bad one is refused before anything is rewritten.
  for (double v : study.speeds) {
    const SpeedOutcome so = previousOutcome(study, run.speedDir(v), v);
    if (reReported(opt, v)) previousBest(study, run.speedDir(v), so.summary);
  }
  return previous_info;
}

/// Readies the results folder for a search: refuses --speed, creates the
/// folder, and loads the checkpoint to resume, or refuses to overwrite one
/// without --fresh.
void prepareSearch(const StudyRun& run, StudyCheckpoint& checkpoint) {
  const StudyRunOptions& opt = run.opt;
  if (!opt.report_speeds.empty())
    throw StudyError("--speed selects the speeds to re-report; it needs --report-only");
  common::makeDirectories(opt.out);
  if (opt.resume) {
    checkpoint.load();
    std::fprintf(stderr, "study %s: resuming with %d checkpointed evaluations\n",
                 run.study.name.c_str(), checkpoint.size());
  } else if (std::filesystem::exists(checkpoint.path()) && !opt.fresh) {
    throw StudyError(checkpoint.path() + " exists: pass --resume to continue that run, or "
                     "--fresh to discard it");
  }
}

/// study_info.json: what the results are of. A re-report keeps the revision
/// that searched (`previous_info`, the folder's).
json studyInfo(const StudyRun& run, const json& previous_info) {
  const Study& study = run.study;
  json info = {{"study", study.name},
               {"study_file", study.file},
               {"seed", study.algorithm.seed},
               {"algorithm", study.algorithm.name},
               {"git_revision", run.opt.git_revision.empty() ? "unknown" : run.opt.git_revision},
               {"model_file", study.model_file},
               {"model_hash", sim::modelHash(run.model)},
               {"start_file", study.start_file}};
  if (run.opt.report_only)
    info["search_git_revision"] =
        previous_info.value("search_git_revision", previous_info.value("git_revision", "unknown"));
  return info;
}

/// Searches one speed from `initial_values` and writes the search's files
/// (study_info.json in a library, best_params.yaml, history.csv, the
/// convergence plot); its wall time goes to `run_info`.
SearchedSpeed searchAndRecord(const StudyRun& run, double speed,
                              const std::vector<double>& initial_values,
                              StudyCheckpoint& checkpoint, json& run_info) {
  const Study& study = run.study;
  const std::string dir = run.speedDir(speed);
  common::makeDirectories(dir);
  if (run.library) common::writeFileAtomic(dir + "/study_info.json", run.info.dump(2) + "\n");
  const Clock::time_point began = Clock::now();
  const SpeedSearch search = searchSpeed(study, run.start, run.model, speed,
                                         toUnit(study, initial_values), checkpoint, run.opt);
  const EvaluationRecord& best = search.history[search.best];
  SearchedSpeed out;
  SpeedOutcome& so = out.outcome;
  so.speed = speed;
  so.best_values = toPhysical(study, best.u);
  so.evaluations = static_cast<int>(search.history.size());
  so.failed = search.failed;
  so.stop_reason = search.stop_reason;
  so.best.cost = best.cost;
  so.best.constraints = best.constraints;
  so.best.failed = best.failed;
  so.best.reason = best.reason;
  out.best_params = applyValues(study, run.start, so.best_values);
  out.best_params.xdot_d = speed;
  controller::writeFsmParams(out.best_params, dir + "/best_params.yaml.tmp");
  std::filesystem::rename(dir + "/best_params.yaml.tmp", dir + "/best_params.yaml");
  common::writeFileAtomic(dir + "/history.csv",
                          historyCsv(study, search.history, search.constraint_names));
  common::writeFileAtomic(dir + "/convergence.dat", convergenceData(search.history));
  plot(convergenceFigure(search.history, speedLabel(study, speed) + ": " + study.algorithm.name),
       dir);
  so.summary = searchSummary(study, speed, search, out.best_params);
  run_info["speeds"].push_back(
      {{"speed", speed},
       {"wall_time_s", std::chrono::duration<double>(Clock::now() - began).count()},
       {"simulated_evaluations", search.simulated}});
  return out;
}

/// Report-only: one speed's search as its folder records it (its record
/// and its best set, already checked by checkReportOnly).
SearchedSpeed previousSearch(const StudyRun& run, double speed) {
  const std::string dir = run.speedDir(speed);
  SearchedSpeed out;
  out.outcome = previousOutcome(run.study, dir, speed);
  out.best_params = previousBest(run.study, dir, out.outcome.summary);
  json search_part;
  for (const char* k : {"study", "speed", "algorithm", "seed", "evaluations",
                        "failed_evaluations", "stop_reason", "best", "best_params", "start"})
    search_part[k] = out.outcome.summary[k];
  out.outcome.summary = std::move(search_part);
  if (run.library) common::writeFileAtomic(dir + "/study_info.json", run.info.dump(2) + "\n");
  std::fprintf(stderr, "study %s: re-reporting the search's best set (evaluation %d of %d)\n",
               speedLabel(run.study, speed).c_str(),
               out.outcome.summary["best"]["eval"].get<int>(), out.outcome.evaluations);
  return out;
}

/// The best set's Monte-Carlo basin (study.basin), written into the
/// speed's stability/ folder beside its report, and its counts in the
/// summary ("basin"). Without a period-one cycle there is no gait to return
/// to: the summary says so and nothing is run.
void reportBasin(const StudyRun& run, double speed, const controller::FsmParams& best,
                 const GaitStability& g, const std::string& dir, json& summary) {
  const Study& study = run.study;
  const std::string label = speedLabel(study, speed);
  if (!g.ok || !g.hasCycle(study.stability.residual_max)) {
    summary["basin"] = {{"starts", 0},
                        {"skipped", g.ok ? g.noCycleReason(study.stability.residual_max) : g.failure}};
    std::fprintf(stderr, "study %s: no basin: the best set has no period-one cycle to return to\n",
                 label.c_str());
    return;
  }
  const poincare::AttractorBasinOptions o = study.basin.options(study.basin.starts);
  std::fprintf(stderr, "study %s: basin of the best set, %d starts within %s, up to %d strides each\n",
               label.c_str(), o.starts, poincare::formatSpread(o.spread).c_str(), o.strides);
  common::ProgressLine line(label + " basin", run.opt.progress);
  const GaitBasin gb = runGaitBasin(run.model, best, speed, study.stability.accuracy, g, o,
                                    study.basin.envelope_margin, progressMonitor(line));
  const poincare::AttractorBasin& b = gb.basin;
  line.finish();
  if (b.stopped)
    throw common::StopRequested(label + ": stopped during the basin; finish the reports with "
                                "`hoptune study " + study.file + " --out " + run.opt.out +
                                " --report-only`");
  const std::string plot_error = writeGaitBasin(gb, run.model, best, speed, study.stability.accuracy,
                                                g, study.basin.plot_axes, "../best_params.yaml", dir);
  if (!plot_error.empty()) std::fprintf(stderr, "study %s: %s\n", label.c_str(), plot_error.c_str());
  const json full = poincare::toJson(b, "xd");
  json orbits = json::array();
  for (const auto& orbit : full["orbits"])
    orbits.push_back({{"period", orbit["period"]}, {"starts", orbit["share"]["count"]},
                      {"mean_xd", orbit["mean"]["xd"]}});
  summary["basin"] = {{"starts", b.options.starts}, {"seed", b.options.seed},
                      {"returned", full["returned"]}, {"periodic", full["periodic"]},
                      {"wandering", full["wandering"]}, {"fell", full["fell"]}, {"orbits", orbits},
                      {"return_tolerance", common::jsonNumber(b.options.return_tolerance)}};
  if (gb.envelope_margin > 0) summary["basin"]["gait_envelope"] = common::jsonNumber(gb.envelope);
  std::fprintf(stderr, "study %s: basin: %s", label.c_str(), gaitBasinSummary(gb).c_str());
}

/// Reports one searched speed: with opt.compare its acceptance runs, the
/// best set's stability report and comparison.md; then summary.json.
/// Returns the speed's outcome with the whole summary.
SpeedOutcome reportSpeed(const StudyRun& run, double speed, SearchedSpeed searched) {
  SpeedOutcome& so = searched.outcome;
  const std::string dir = run.speedDir(speed);
  if (run.opt.compare) {
    const AcceptanceResult a = runAcceptance(run.study, run.model, run.start, searched.best_params,
                                             speed, run.opt.report_stability, run.opt.progress);
    if (a.stability)
      writeStabilityReport(a.best_gait, run.model, searched.best_params,
                           gaitStabilityOptions(run.study, true), "best_params.yaml",
                           run.study.model_file, dir + "/stability");
    if (a.stability && run.study.basin.starts > 0 && !a.best_gait.stopped && !a.stopped &&
        !common::stopRequested())
      reportBasin(run, speed, searched.best_params, a.best_gait, dir + "/stability", so.summary);
    // Stopped in the report phase: the search's files and the partial
    // stability report stay; summary.json and comparison.md are not written,
    // so nothing reads as a finished report.
    if (a.best_gait.stopped || a.stopped || common::stopRequested())
      throw common::StopRequested(
          speedLabel(run.study, speed) + ": stopped during the report phase; the search's " +
          "results are in " + dir + (a.stability ? " with a partial stability/ report" : "") +
          "; finish the reports with `hoptune study " + run.study.file + " --out " + run.opt.out +
          " --report-only`");
    addAcceptanceSummary(run.study, a, so.summary);
    common::writeFileAtomic(dir + "/comparison.md",
                            comparisonMarkdown(run.study, run.start, so, a));
  }
  common::writeFileAtomic(dir + "/summary.json", so.summary.dump(2) + "\n");
  return std::move(so);
}

/// Writes a gait library's library.md and its figures library and
/// library_gains (each .dat, .gp, .png, .svg).
void writeLibrary(const Study& study, const std::vector<SpeedOutcome>& speeds,
                  const std::string& out) {
  common::writeFileAtomic(out + "/library.md", libraryMarkdown(study, speeds));
  common::writeFileAtomic(out + "/library.dat", libraryData(speeds));
  plot(libraryFigure(study, speeds), out);
  plot(libraryGainsFigure(study, speeds), out);
}

}  // namespace

std::vector<double> toPhysical(const Study& study, const std::vector<double>& u) {
  std::vector<double> v(u.size());
  for (size_t i = 0; i < u.size(); ++i) {
    const TunedParameter& p = study.parameters[i];
    const double t = std::clamp(u[i], 0.0, 1.0);
    if (t == 0 || t == 1) {  // the bounds exactly, not one ulp off through exp(log())
      v[i] = t == 0 ? p.lower : p.upper;
      continue;
    }
    v[i] = p.log_scale ? std::exp(std::log(p.lower) + t * (std::log(p.upper) - std::log(p.lower)))
                       : p.lower + t * (p.upper - p.lower);
    v[i] = std::clamp(v[i], p.lower, p.upper);
  }
  return v;
}

std::vector<double> toUnit(const Study& study, const std::vector<double>& values) {
  std::vector<double> u(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    const TunedParameter& p = study.parameters[i];
    u[i] = p.log_scale ? (std::log(values[i]) - std::log(p.lower)) /
                             (std::log(p.upper) - std::log(p.lower))
                       : (values[i] - p.lower) / (p.upper - p.lower);
    u[i] = std::clamp(u[i], 0.0, 1.0);
  }
  return u;
}

controller::FsmParams applyValues(const Study& study, controller::FsmParams base,
                                  const std::vector<double>& values) {
  for (size_t i = 0; i < values.size(); ++i) base.*(field(study.parameters[i].key).member) = values[i];
  return base;
}

std::vector<double> tunedValues(const Study& study, const controller::FsmParams& params) {
  std::vector<double> values;
  for (const auto& p : study.parameters) values.push_back(params.*(field(p.key).member));
  return values;
}

std::string speedLabel(const Study& study, double speed) {
  char b[64];
  std::snprintf(b, sizeof b, "%s v=%.2f", study.name.c_str(), speed);
  return b;
}

std::string speedDirName(double speed) {
  char b[32];
  std::snprintf(b, sizeof b, "v_%.2f", speed);
  return b;
}

std::string gitRevision(const std::string& dir) {
  // git without a shell: `dir` is one argument, never parsed.
  auto run = [&](std::vector<std::string> args) {
    args.insert(args.begin(), {"git", "-C", dir});
    std::string out = common::captureProgram({args, "", "", ""}).value_or("");
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    return out;
  };
  const std::string sha = run({"rev-parse", "HEAD"});
  if (sha.empty()) return "unknown";
  const std::string dirty =
      run({"status", "--porcelain", "--untracked-files=no", "--", "src", "apps", "studies"});
  return dirty.empty() ? sha : sha + "-dirty";
}

StudyOutcome runStudy(const Study& study, const StudyRunOptions& opt) {
  auto resolve = [&](const std::string& p) { return opt.resolve ? opt.resolve(p) : p; };
  StudyRun run{study,
               opt,
               sim::loadModelParams(resolve(study.model_file)),
               controller::readFsmParams(resolve(study.start_file)),
               study.speeds.size() > 1,
               {}};
  StudyCheckpoint checkpoint(opt.out + "/checkpoint.json", checkpointHash(study),
                             study.model_file, sim::modelHash(run.model));
  // Report-only: the search is the one already in opt.out.
  json previous_info;
  if (opt.report_only)
    previous_info = checkReportOnly(run);
  else
    prepareSearch(run, checkpoint);
  common::writeFileAtomic(opt.out + "/study.yaml", toYaml(study));
  run.info = studyInfo(run, previous_info);
  common::writeFileAtomic(opt.out + "/study_info.json", run.info.dump(2) + "\n");

  StudyOutcome outcome;
  json run_info = {{"threads", omp_get_max_threads()}, {"speeds", json::array()}};
  if (parallel::size() > 1) run_info["mpi_ranks"] = parallel::size();
  WarmStart warm_start(study, opt.resolve);
  for (double speed : study.speeds) {
    SearchedSpeed searched;
    if (!opt.report_only) {
      searched = searchAndRecord(run, speed, warm_start.valuesFor(speed), checkpoint, run_info);
      warm_start.add(speed, searched.outcome.best_values);
    } else if (reReported(opt, speed)) {
      searched = previousSearch(run, speed);
    } else {  // this speed keeps its report
      outcome.speeds.push_back(previousOutcome(study, run.speedDir(speed), speed));
      continue;
    }
    outcome.speeds.push_back(reportSpeed(run, speed, std::move(searched)));
  }
  if (run.library) writeLibrary(study, outcome.speeds, opt.out);
  if (!opt.report_only) {  // a re-report leaves the search's checkpoint and timings alone
    checkpoint.save();
    // Which rank ran how many of the shared tasks (parallel/cluster.h).
    if (parallel::size() > 1) run_info["mpi_tasks_per_rank"] = parallel::tasksByRank();
    common::writeFileAtomic(opt.out + "/run_info.json", run_info.dump(2) + "\n");
  }
  return outcome;
}

std::string recordedBestDifference(const Study& study, const json& summary,
                                   const controller::FsmParams& params) {
  std::string diff;
  auto differs = [&diff](const std::string& key) { diff += (diff.empty() ? "" : ", ") + key; };
  const json& all = summary.contains("best_params") ? summary["best_params"] : json();
  for (const auto& f : controller::kFsmParamFields) {
    const bool rec = all.is_object() && all.contains(f.key) && all[f.key].is_number();
    if (!rec || all[f.key].get<double>() != params.*(f.member)) differs(f.key);
  }
  const json& values = summary.contains("best") && summary["best"].contains("values")
                           ? summary["best"]["values"]
                           : json();
  for (const auto& p : study.parameters) {
    const bool rec = values.is_object() && values.contains(p.key) && values[p.key].is_number();
    if ((!rec || values[p.key].get<double>() != params.*(field(p.key).member)) &&
        (", " + diff + ",").find(", " + p.key + ",") == std::string::npos)
      differs("best.values." + p.key);
  }
  return diff;
}

GaitStabilityOptions gaitStabilityOptions(const Study& study, bool report) {
  GaitStabilityOptions go;
  go.accuracy = study.stability.accuracy;
  go.settle = study.stability.settle;
  go.epsilon = study.stability.epsilon;
  go.newton = study.stability.newton;
  go.step_study = go.check_decay = report;
  go.initial = study.initial;
  go.method = study.stability.method;
  go.orbit = study.stability.orbit;
  go.regression = study.stability.regression;
  go.amplitudes = study.stability.amplitudes;
  go.pairs_undecided = study.stability.pairs_undecided;
  go.stop_without_cycle = study.stability.stop_without_cycle;
  go.residual_max = study.stability.residual_max;
  return go;
}

}  // namespace hoptune::optimize
