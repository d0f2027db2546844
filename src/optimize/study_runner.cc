#include "optimize/study_runner.h"

#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/atomic_file.h"
#include "common/gnuplot.h"
#include "common/json_number.h"
#include "common/process.h"
#include "common/text.h"
#include "optimize/gait_stability.h"
#include "optimize/search/search.h"
#include "optimize/study_checkpoint.h"
#include "sim/run_output.h"
#include "sim/speed_sweep.h"

namespace hoptune::optimize {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

const controller::FsmParamField& field(const std::string& key) {
  if (const auto* f = controller::findFsmParamField(key)) return *f;
  throw StudyError("unknown FSM parameter '" + key + "'");
}

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  char b[32];
  const int t = static_cast<int>(s + 0.5);
  if (t >= 3600)
    std::snprintf(b, sizeof b, "%dh%02dm%02ds", t / 3600, t / 60 % 60, t % 60);
  else
    std::snprintf(b, sizeof b, "%dm%02ds", t / 60, t % 60);
  return b;
}

double fromNullable(const json& j) { return j.is_number() ? j.get<double>() : NAN; }

std::string speedDirName(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "v_%.2f", v);
  return b;
}

/// Live progress on stderr: one rewritten line on a terminal, a line per
/// ten evaluations otherwise (CI logs).
class Progress {
 public:
  Progress(bool on, std::string label, int budget)
      : on_(on), tty_(isatty(fileno(stderr))), label_(std::move(label)), budget_(budget),
        start_(Clock::now()) {}
  void update(int done, int simulated, double best, int failed) {
    if (!on_) return;
    const double el = std::chrono::duration<double>(Clock::now() - start_).count();
    const double eta = simulated > 0 && done < budget_
                           ? el / simulated * (budget_ - done)
                           : (done >= budget_ ? 0.0 : NAN);
    if (!tty_ && done % 10 != 0 && done != budget_) return;
    std::fprintf(stderr, "%sstudy %s: eval %d/%d | best %s | failed %d | %s elapsed, ETA %s%s",
                 tty_ ? "\r" : "", label_.c_str(), done, budget_, common::tableNumber(best, "%.5g").c_str(), failed,
                 hms(el).c_str(), hms(eta).c_str(), tty_ ? "   " : "\n");
    std::fflush(stderr);
  }
  void done() {
    if (on_ && tty_) std::fprintf(stderr, "\n");
  }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  bool on_, tty_;
  std::string label_;
  int budget_;
  Clock::time_point start_;
};

json metricsOf(const sim::SpeedRun& r, int window) {
  json j = sim::metricsJson(r.metrics);
  j["speed_rms"] = common::jsonNumber(speedRms(r.result.summary, r.desired_speed, window));
  return j;
}

std::string historyCsv(const Study& study, const std::vector<EvaluationRecord>& history,
                       const std::vector<std::string>& constraint_names) {
  std::ostringstream os;
  os.precision(10);
  os << "eval,cost,penalized,failed";
  for (const auto& p : study.parameters) os << "," << p.key;
  os << ",speed_rms,mean_speed,period,pitch_min,pitch_max,cost_of_transport,spectral_radius";
  for (const auto& c : constraint_names) os << ",g_" << c;
  os << ",reason\n";
  for (size_t i = 0; i < history.size(); ++i) {
    const EvaluationRecord& r = history[i];
    os << i + 1 << "," << r.cost << "," << r.penalized << "," << (r.failed ? 1 : 0);
    for (double v : toPhysical(study, r.u)) os << "," << v;
    for (double v : {r.speed_rms, r.mean_speed, r.period, r.pitch_min, r.pitch_max,
                     r.cost_of_transport, r.spectral_radius})
      os << "," << (std::isfinite(v) ? std::to_string(v) : "");
    for (double g : r.constraints) os << "," << g;
    std::string reason = r.reason;
    for (char& c : reason)
      if (c == ',' || c == '"' || c == '\n') c = ';';
    os << "," << reason << "\n";
  }
  return os.str();
}

void convergencePlot(const std::string& dir, const std::vector<EvaluationRecord>& history,
                     const std::string& title) {
  std::ostringstream dat;
  dat.precision(10);
  double best = INFINITY;
  for (size_t i = 0; i < history.size(); ++i) {
    best = std::min(best, history[i].penalized);
    dat << i + 1 << " " << history[i].penalized << " " << best << " "
        << (history[i].failed ? 1 : 0) << "\n";
  }
  common::writeFileAtomic(dir + "/convergence.dat", dat.str());
  const std::string gp =
      "set terminal pngcairo size 800,480 font 'Sans,10'\nset output " +
      common::gnuplotQuoted(dir + "/convergence.png") + "\nset title " + common::gnuplotQuoted(title) +
      " noenhanced\nset grid\nset logscale y\nset xlabel 'evaluation'\n"
      "set ylabel 'cost (penalized)'\nset key top right\n"
      "plot " + common::gnuplotQuoted(dir + "/convergence.dat") + " u 1:($4==0?$2:1/0) w p pt 7 ps 0.6 lc rgb '#7f7f7f' "
      "t 'candidate', '' u 1:($4==1?$2:1/0) w p pt 2 ps 0.8 lc rgb '#d62728' t 'failed (fell)', "
      "'' u 1:3 w steps lw 2 lc rgb '#1f77b4' t 'best so far'\n";
  std::string err;
  if (!common::runGnuplotScript(gp, dir + "/convergence.gp", &err))
    std::fprintf(stderr, "study: convergence plot: %s\n", err.c_str());
}

// Report-only: whether `speed` is re-reported (every speed when none is named).
bool reReported(const StudyRunOptions& opt, double speed) {
  return opt.report_speeds.empty() ||
         std::any_of(opt.report_speeds.begin(), opt.report_speeds.end(),
                     [speed](double v) { return std::abs(v - speed) < 1e-9; });
}

// Report-only: a speed's outcome as its search recorded it in summary.json.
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
    so.best.cost = fromNullable(so.summary.at("best").at("cost"));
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

// Report-only: the speed's best_params.yaml, which must be the recorded best
// (an edited set would be reported as the search's result).
controller::FsmParams previousBest(const Study& study, const std::string& dir, const json& summary) {
  const std::string path = dir + "/best_params.yaml";
  const controller::FsmParams p = controller::readFsmParams(path);
  const std::string diff = recordedBestDifference(study, summary, p);
  if (!diff.empty())
    throw StudyError("--report-only: " + path + ": " + diff +
                     " is not the value summary.json records for the search's best");
  return p;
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

std::string gitRevision(const std::string& dir) {
  // git without a shell: `dir` is one argument, never parsed.
  auto run = [&](std::vector<std::string> args) {
    args.insert(args.begin(), {"git", "-C", dir});
    std::string out = common::captureProgram({args, "", ""}).value_or("");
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
  const sim::ModelParams model = sim::loadModelParams(resolve(study.model_file));
  const controller::FsmParams start = controller::readFsmParams(resolve(study.start_file));
  const bool library = study.speeds.size() > 1;
  const std::string resolved = toYaml(study);
  StudyCheckpoint checkpoint(opt.out + "/checkpoint.json", checkpointHash(study));
  // Report-only: the search is the one already in opt.out. Only a study whose
  // searches are the same (same checkpoint hash: only report, acceptance or
  // description settings differ) on the same model may re-report it.
  json previous_info;
  if (opt.report_only) {
    if (opt.resume || opt.fresh)
      throw StudyError("--report-only re-reports the search in " + opt.out +
                       "; it cannot be combined with --resume or --fresh");
    Study previous;
    try {
      previous = loadStudy(opt.out + "/study.yaml", resolve);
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
    if (previous_info.value("model_hash", "") != sim::modelHash(model))
      throw StudyError("--report-only: the model " + study.model_file + " hashes to " +
                       sim::modelHash(model) + ", but the search in " + opt.out + " used " +
                       previous_info.value("model_hash", "") + "; run the study again");
    for (double v : opt.report_speeds)
      if (!findStudySpeed(study, v))
        throw StudyError("--speed " + common::tableNumber(v) + ": not a speed of the study (its speeds: " +
                         studySpeedList(study) + ")");
    // Every speed's record, and each re-reported best set, is read once here
    // so that a bad one is refused before anything is rewritten.
    for (double v : study.speeds) {
      const std::string dir = library ? opt.out + "/" + speedDirName(v) : opt.out;
      const SpeedOutcome so = previousOutcome(study, dir, v);
      if (reReported(opt, v)) previousBest(study, dir, so.summary);
    }
  } else {
    if (!opt.report_speeds.empty())
      throw StudyError("--speed selects the speeds to re-report; it needs --report-only");
    common::makeDirectories(opt.out);
    if (opt.resume) {
      checkpoint.load();
      std::fprintf(stderr, "study %s: resuming with %d checkpointed evaluations\n",
                   study.name.c_str(), checkpoint.size());
    } else if (std::filesystem::exists(opt.out + "/checkpoint.json") && !opt.fresh) {
      throw StudyError(opt.out + "/checkpoint.json exists: pass --resume to continue that run, or "
                       "--fresh to discard it");
    }
  }
  common::writeFileAtomic(opt.out + "/study.yaml", resolved);
  json info = {{"study", study.name},
               {"study_file", study.file},
               {"seed", study.algorithm.seed},
               {"algorithm", study.algorithm.name},
               {"git_revision", opt.git_revision.empty() ? "unknown" : opt.git_revision},
               {"model_file", study.model_file},
               {"model_hash", sim::modelHash(model)},
               {"start_file", study.start_file}};
  if (opt.report_only)
    info["search_git_revision"] =
        previous_info.value("search_git_revision", previous_info.value("git_revision", "unknown"));
  common::writeFileAtomic(opt.out + "/study_info.json", info.dump(2) + "\n");

  StudyOutcome outcome;
  json run_info = {{"threads", omp_get_max_threads()}, {"speeds", json::array()}};
  std::vector<double> initial_values;
  for (const auto& p : study.parameters) initial_values.push_back(p.initial);
  // Warm start: each speed starts from the best set of the speed tuned
  // before it that is nearest to it (the earlier-tuned one on a tie). For an
  // ascending list that is the previous speed; a list that starts in the
  // middle ([1.0, 1.25, 0.75, ...]) grows the library outward both ways.
  std::vector<std::pair<double, std::vector<double>>> tuned_sets;
  auto warmStart = [&](double speed) -> const std::vector<double>& {
    const std::vector<double>* nearest = &initial_values;
    double d_min = INFINITY;
    for (const auto& [v, values] : tuned_sets)
      if (std::abs(v - speed) < d_min) {
        d_min = std::abs(v - speed);
        nearest = &values;
      }
    return *nearest;
  };
  const double w = study.algorithm.penalty_weight;

  for (double speed : study.speeds) {
    const std::string dir = library ? opt.out + "/" + speedDirName(speed) : opt.out;
    char label[64];
    std::snprintf(label, sizeof label, "%s v=%.2f", study.name.c_str(), speed);
    SpeedOutcome so;
    so.speed = speed;
    controller::FsmParams best_params;
    json summary;
    // What the report needs from the search.
    int best_eval = 0;
    double best_penalized = NAN, start_penalized = NAN;
    if (opt.report_only) {
      so = previousOutcome(study, dir, speed);
      if (!reReported(opt, speed)) {  // this speed keeps its report
        outcome.speeds.push_back(std::move(so));
        continue;
      }
      best_params = previousBest(study, dir, so.summary);
      for (const char* k : {"study", "speed", "algorithm", "seed", "evaluations",
                            "failed_evaluations", "stop_reason", "best", "best_params", "start"})
        summary[k] = so.summary[k];
      best_eval = so.summary["best"]["eval"].get<int>();
      best_penalized = fromNullable(so.summary["best"]["penalized"]);
      start_penalized = fromNullable(so.summary["start"]["penalized"]);
      if (library) common::writeFileAtomic(dir + "/study_info.json", info.dump(2) + "\n");
      std::fprintf(stderr, "study %s: re-reporting the search's best set (evaluation %d of %d)\n",
                   label, best_eval, so.evaluations);
    } else {
    common::makeDirectories(dir);
    if (library) common::writeFileAtomic(dir + "/study_info.json", info.dump(2) + "\n");
    const std::string skey = speedKey(speed);
    CandidateEvaluator evaluator(study, start, makeScenarios(model, study, speed, study.ensemble));
    const std::vector<double> u0 =
        toUnit(study, library && study.warm_start ? warmStart(speed) : initial_values);

    Progress progress(opt.progress, label, study.algorithm.max_evaluations);
    std::vector<EvaluationRecord> history;
    int simulated = 0, failed = 0;
    double best_so_far = INFINITY;

    // Answers a batch from the checkpoint where it can, simulates the rest
    // in parallel, and checkpoints each candidate as it completes.
    auto scoreBatch = [&](const std::vector<std::vector<double>>& us) {
      std::vector<EvaluationRecord> recs(us.size());
      std::vector<int> todo;
      for (size_t i = 0; i < us.size(); ++i) {
        if (const EvaluationRecord* r = checkpoint.find(skey, candidateKey(us[i])))
          recs[i] = *r;
        else
          todo.push_back(static_cast<int>(i));
      }
      if (!todo.empty()) {
        std::vector<controller::FsmParams> cands;
        for (int i : todo) cands.push_back(applyValues(study, start, toPhysical(study, us[i])));
        evaluator.evaluate(cands, [&](int j, const CandidateScore& c) {
          recs[todo[j]] = makeEvaluationRecord(us[todo[j]], c, w);
          checkpoint.add(skey, recs[todo[j]]);
          checkpoint.save();
          ++simulated;
          if (opt.after_checkpoint) opt.after_checkpoint(checkpoint.size());
        });
      }
      return recs;
    };
    auto evaluateBatch = [&](const std::vector<std::vector<double>>& us) {
      std::vector<search::Evaluation> evs;
      for (const EvaluationRecord& r : scoreBatch(us)) {
        history.push_back(r);
        failed += r.failed;
        best_so_far = std::min(best_so_far, r.penalized);
        progress.update(static_cast<int>(history.size()), simulated, best_so_far, failed);
        search::Evaluation e;
        e.objective = r.cost;
        e.constraints = r.constraints;
        e.failed = r.failed;
        evs.push_back(e);
      }
      return evs;
    };

    search::Problem problem;
    problem.dimension = static_cast<int>(study.parameters.size());
    problem.num_constraints = evaluator.numConstraints();
    problem.initial = u0;
    problem.evaluate = evaluateBatch;
    search::Settings settings;
    settings.algorithm = study.algorithm.name;
    settings.max_evaluations = study.algorithm.max_evaluations;
    settings.seed = study.algorithm.seed;
    settings.initial_step = study.algorithm.initial_step;
    settings.population = study.algorithm.population;
    settings.x_tolerance = study.algorithm.x_tolerance;
    settings.f_tolerance = study.algorithm.f_tolerance;
    settings.penalty_weight = w;
    settings.ipopt.fd_step = study.algorithm.fd_step;
    const search::Result result = search::runSearch(problem, settings);
    progress.done();

    // The baseline's score: the start point, from the history or evaluated now.
    const EvaluationRecord start_rec = scoreBatch({u0}).front();

    // Best: lowest penalized cost over the history (first on ties).
    size_t best_i = 0;
    for (size_t i = 1; i < history.size(); ++i)
      if (history[i].penalized < history[best_i].penalized) best_i = i;
    const EvaluationRecord& best = history[best_i];
    so.best_values = toPhysical(study, best.u);
    so.evaluations = static_cast<int>(history.size());
    so.failed = failed;
    so.stop_reason = result.stop_reason;
    best_params = applyValues(study, start, so.best_values);
    best_params.xdot_d = speed;
    controller::writeFsmParams(best_params, dir + "/best_params.yaml.tmp");
    std::filesystem::rename(dir + "/best_params.yaml.tmp", dir + "/best_params.yaml");
    common::writeFileAtomic(dir + "/history.csv",
                         historyCsv(study, history, evaluator.constraintNames()));
    convergencePlot(dir, history, std::string(label) + ": " + study.algorithm.name);
    tuned_sets.emplace_back(speed, so.best_values);

    summary["study"] = study.name;
    summary["speed"] = speed;
    summary["algorithm"] = study.algorithm.name;
    summary["seed"] = study.algorithm.seed;
    summary["evaluations"] = so.evaluations;
    summary["failed_evaluations"] = so.failed;
    summary["stop_reason"] = so.stop_reason;
    summary["best"] = {{"eval", best_i + 1}, {"cost", best.cost}, {"penalized", best.penalized},
                       {"feasible", [&] {
                          for (double g : best.constraints)
                            if (g > 0) return false;
                          return !best.failed;
                        }()},
                       {"values", json::object()}};
    for (size_t i = 0; i < study.parameters.size(); ++i)
      summary["best"]["values"][study.parameters[i].key] = so.best_values[i];
    summary["best_params"] = json::object();
    for (const auto& f : controller::kFsmParamFields)
      summary["best_params"][f.key] = best_params.*(f.member);
    summary["start"] = {{"cost", start_rec.cost}, {"penalized", start_rec.penalized},
                        {"failed", start_rec.failed}, {"reason", start_rec.reason}};
    best_eval = static_cast<int>(best_i) + 1;
    best_penalized = best.penalized;
    start_penalized = start_rec.penalized;
    so.best.cost = best.cost;
    so.best.constraints = best.constraints;
    so.best.failed = best.failed;
    so.best.reason = best.reason;
    run_info["speeds"].push_back({{"speed", speed}, {"wall_time_s", progress.elapsed()},
                                  {"simulated_evaluations", simulated}});
    }

    // Acceptance-length runs of the start set and the best set (nominal model).
    if (opt.compare) {
      controller::FsmParams start_at = start;
      start_at.xdot_d = speed;
      std::fprintf(stderr, "study %s: %.0f s runs of the start and best sets\n", label,
                   study.acceptance.duration);
      sim::SpeedRun runs[2];
#pragma omp parallel for schedule(static, 1)
      for (int k = 0; k < 2; ++k)
        runs[k] = sim::runAtSpeed(model, k == 0 ? start_at : best_params, speed,
                                  study.acceptance.duration, study.initial, false);
      summary["acceptance_run"] = metricsOf(runs[1], study.window);
      summary["start_run"] = metricsOf(runs[0], study.window);
      double rho[2] = {NAN, NAN};
      std::string rho_note[2];
      double rho_lo = NAN, rho_hi = NAN;
      if (opt.report_stability) {
        const GaitStabilityOptions go = gaitStabilityOptions(study, true);
        for (int k = 1; k >= 0; --k) {
          // In a library only the best set is analysed: the start set (the
          // study's start file, not the speed's warm start) was tuned for
          // another speed, so its radius here tells little, and each radius
          // costs tens of strides per speed.
          if (k == 0 && library) {
            rho_note[0] = "not analysed in a library";
            continue;
          }
          std::fprintf(stderr, "study %s: stability of the %s set\n", label, k ? "best" : "start");
          // The best set gets the full report (step-size study, decay check);
          // the start set only its spectral radius.
          GaitStabilityOptions gk = go;
          gk.step_study = gk.check_decay = k == 1;
          const GaitStability g = analyzeGait(model, k ? best_params : start_at, speed, gk);
          // A spectral radius means something only at a fixed point: none is
          // recorded for a gait without a period-one cycle.
          const bool cycle = g.hasCycle(study.stability.residual_max);
          rho[k] = cycle ? g.spectral_radius() : NAN;
          rho_note[k] = g.noCycleReason(study.stability.residual_max);
          if (k == 1 && cycle && g.method == StabilityMethod::kRegression) {
            rho_lo = g.regression.radius_lower;
            rho_hi = g.regression.radius_upper;
            // The undecided first cloud, when a larger one replaced it.
            if (g.first_pairs > 0)
              summary["spectral_radius_first_cloud"] = {{"pairs", g.first_pairs},
                                                        {"spectral_radius", g.first_radius},
                                                        {"lower", g.first_lower},
                                                        {"upper", g.first_upper}};
          }
          if (k == 1)
            writeStabilityReport(g, model, best_params, gk, "best_params.yaml", study.model_file,
                                 dir + "/stability");
        }
        summary["stability_method"] = toString(study.stability.method);
        if (study.stability.method == StabilityMethod::kRegression) {
          summary["spectral_radius_lower"] = common::jsonNumber(rho_lo);
          summary["spectral_radius_upper"] = common::jsonNumber(rho_hi);
          summary["spectral_radius_confidence"] = study.stability.regression.confidence;
        }
        summary["spectral_radius"] = common::jsonNumber(rho[1]);
        summary["spectral_radius_note"] = rho_note[1];
        summary["start_spectral_radius"] = common::jsonNumber(rho[0]);
        summary["start_spectral_radius_note"] = rho_note[0];
      }
      // comparison.md
      std::ostringstream md;
      md << "# " << study.name << " at ẋ_d = " << common::tableNumber(speed, "%.2f")
         << " m/s: start set against the tuned set\n\n"
         << "Start set `" << study.start_file << "`; tuned set `best_params.yaml` (evaluation "
         << best_eval << " of " << so.evaluations << ", " << study.algorithm.name << ", seed "
         << study.algorithm.seed << "). Runs of " << common::tableNumber(study.acceptance.duration, "%.0f")
         << " s on the nominal model from the study's initial condition; metrics over the last "
         << study.window << " hops.\n\n| | start | tuned |\n|---|---|---|\n";
      auto row = [&](const std::string& name, const std::string& a, const std::string& b) {
        md << "| " << name << " | " << a << " | " << b << " |\n";
      };
      row("study cost (penalized)", common::tableNumber(start_penalized), common::tableNumber(best_penalized));
      auto outcome = [](const sim::SpeedRun& r) {
        return r.metrics.fell ? "fell: " + r.metrics.fall_detail : std::string("no fall");
      };
      row("outcome", outcome(runs[0]), outcome(runs[1]));
      auto m = [&](auto get, const char* f) {
        return std::make_pair(common::tableNumber(get(runs[0]), f), common::tableNumber(get(runs[1]), f));
      };
      auto add = [&](const std::string& n, std::pair<std::string, std::string> p) {
        row(n, p.first, p.second);
      };
      add("hops", m([](const sim::SpeedRun& r) { return double(r.metrics.hops); }, "%.0f"));
      add("mean speed [m/s]", m([](const sim::SpeedRun& r) { return r.metrics.mean_speed; }, "%.3f"));
      add("speed RMS error [m/s]",
          m([&](const sim::SpeedRun& r) { return speedRms(r.result.summary, speed, study.window); },
            "%.3f"));
      add("hop period [s]", m([](const sim::SpeedRun& r) { return r.metrics.mean_period; }, "%.3f"));
      add("pitch min [deg]",
          m([](const sim::SpeedRun& r) { return r.metrics.pitch_min * 180 / M_PI; }, "%.1f"));
      add("pitch max [deg]",
          m([](const sim::SpeedRun& r) { return r.metrics.pitch_max * 180 / M_PI; }, "%.1f"));
      add("cost of transport",
          m([](const sim::SpeedRun& r) { return r.metrics.cost_of_transport; }, "%.2f"));
      add("supply energy per hop [J]",
          m([](const sim::SpeedRun& r) { return r.metrics.supply_energy_per_hop; }, "%.0f"));
      if (opt.report_stability)
        row("spectral radius" + std::string(study.stability.method == StabilityMethod::kRegression
                                                ? " (regression; tuned: with its bootstrap interval)"
                                                : ""),
            rho_note[0].empty() ? common::tableNumber(rho[0]) : "– (" + rho_note[0] + ")",
            rho_note[1].empty() ? common::tableNumber(rho[1]) + (std::isfinite(rho_hi) ? " [" + common::tableNumber(rho_lo) + ", " +
                                                                             common::tableNumber(rho_hi) + "]"
                                                                       : "")
                                : "– (" + rho_note[1] + ")");
      md << "\n## Tuned values\n\n| parameter | start | tuned | bounds | scale |\n|---|---|---|---|---|\n";
      for (size_t i = 0; i < study.parameters.size(); ++i) {
        const auto& p = study.parameters[i];
        md << "| " << p.key << " | " << common::tableNumber(start.*(field(p.key).member), "%.5g") << " | "
           << common::tableNumber(so.best_values[i], "%.5g") << " | [" << common::tableNumber(p.lower, "%.4g") << ", "
           << common::tableNumber(p.upper, "%.4g") << "] | " << (p.log_scale ? "log" : "linear") << " |\n";
      }
      md << "\n![convergence](convergence.png)\n";
      if (opt.report_stability) md << "\nStability report: [stability/stability.md](stability/stability.md)\n";
      common::writeFileAtomic(dir + "/comparison.md", md.str());
    }
    common::writeFileAtomic(dir + "/summary.json", summary.dump(2) + "\n");
    so.summary = summary;
    outcome.speeds.push_back(std::move(so));
  }

  if (library) {
    // The table and the reach read the speeds in ascending order, whatever
    // order they were tuned in.
    std::vector<const SpeedOutcome*> by_speed;
    for (const auto& s : outcome.speeds) by_speed.push_back(&s);
    std::stable_sort(by_speed.begin(), by_speed.end(),
                     [](const SpeedOutcome* a, const SpeedOutcome* b) { return a->speed < b->speed; });
    std::ostringstream md, dat;
    bool any_rho = false, any_interval = false;
    md << "# Gait library: " << study.name << "\n\nOne tuned set per desired speed ("
       << study.algorithm.name << ", " << study.algorithm.max_evaluations
       << " evaluations each"
       << (study.warm_start ? ", each speed started from the best set of the nearest speed tuned before it" : "")
       << "). Acceptance runs of " << common::tableNumber(study.acceptance.duration, "%.0f") << " s.\n\n"
       << "| ẋ_d [m/s] | outcome | mean speed [m/s] | speed RMS [m/s] | period [s] | pitch [deg] "
          "| CoT | "
       << (study.stability.method == StabilityMethod::kRegression
               ? "spectral radius [" + common::tableNumber(100 * study.stability.regression.confidence, "%.0f") +
                     " % interval], reduced map"
               : std::string("spectral radius"))
       << " | folder |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const SpeedOutcome* sp : by_speed) {
      const SpeedOutcome& s = *sp;
      const json& a = s.summary.contains("acceptance_run") ? s.summary["acceptance_run"] : json();
      auto g = [&](const char* k) { return a.is_object() ? fromNullable(a[k]) : NAN; };
      const bool fell = a.is_object() && a.value("fell", true);
      const double rho = s.summary.contains("spectral_radius") ? fromNullable(s.summary["spectral_radius"]) : NAN;
      md << "| " << common::tableNumber(s.speed, "%.2f") << " | " << (a.is_object() ? (fell ? "fell" : "no fall") : "–")
         << " | " << common::tableNumber(g("mean_speed"), "%.3f") << " | " << common::tableNumber(g("speed_rms"), "%.3f") << " | "
         << common::tableNumber(g("mean_period"), "%.3f") << " | " << common::tableNumber(g("pitch_min") * 180 / M_PI, "%.1f")
         << " … " << common::tableNumber(g("pitch_max") * 180 / M_PI, "%.1f") << " | "
         << common::tableNumber(g("cost_of_transport"), "%.2f") << " | " << common::tableNumber(rho, "%.3f")
         << (s.summary.contains("spectral_radius_upper") && std::isfinite(rho)
                 ? " [" + common::tableNumber(fromNullable(s.summary["spectral_radius_lower"]), "%.2f") + ", " +
                       common::tableNumber(fromNullable(s.summary["spectral_radius_upper"]), "%.2f") + "]"
                 : std::string())
         << (s.summary.contains("spectral_radius_first_cloud") && std::isfinite(rho) ? " ¹" : "")
         << " | ["
         << speedDirName(s.speed) << "](" << speedDirName(s.speed) << "/comparison.md) |\n";
      // Columns: speed, mean, RMS, fell, ρ, and the interval's ends (NaN
      // without a cycle or without an interval).
      auto summaryValue = [&](const char* k) {
        return std::isfinite(rho) && s.summary.contains(k) ? fromNullable(s.summary[k]) : NAN;
      };
      dat << s.speed << " " << g("mean_speed") << " " << g("speed_rms") << " " << (fell ? 1 : 0)
          << " " << (std::isfinite(rho) ? rho : NAN) << " " << summaryValue("spectral_radius_lower")
          << " " << summaryValue("spectral_radius_upper") << "\n";
      any_rho = any_rho || std::isfinite(rho);
      any_interval = any_interval || std::isfinite(summaryValue("spectral_radius_upper"));
    }
    // Which radii come from the second, larger cloud, and what the first said.
    std::string second;
    for (const SpeedOutcome* sp : by_speed) {
      if (!sp->summary.contains("spectral_radius_first_cloud")) continue;
      const json& f = sp->summary["spectral_radius_first_cloud"];
      second += (second.empty() ? "" : "; ") + common::tableNumber(sp->speed, "%.2f") + " m/s: " +
                common::tableNumber(fromNullable(f["spectral_radius"]), "%.3f") + " [" +
                common::tableNumber(fromNullable(f["lower"]), "%.2f") + ", " + common::tableNumber(fromNullable(f["upper"]), "%.2f") +
                "] with " + std::to_string(f["pairs"].get<int>()) + " pairs";
    }
    if (!second.empty())
      md << "\n¹ From a second cloud of " << study.stability.pairs_undecided
         << " pairs (`stability.pairs_undecided`), run because the first cloud's interval "
            "contained 1: "
         << second << ".\n";
    // The reach, stated plainly.
    double reach = NAN, fastest = -INFINITY, fastest_at = NAN, fastest_rms = NAN;
    for (const SpeedOutcome* sp : by_speed) {
      const SpeedOutcome& s = *sp;
      const json& a = s.summary.contains("acceptance_run") ? s.summary["acceptance_run"] : json();
      if (!a.is_object()) break;
      if (a.value("fell", true)) break;
      reach = s.speed;
    }
    for (const auto& s : outcome.speeds) {
      const json& a = s.summary.contains("acceptance_run") ? s.summary["acceptance_run"] : json();
      if (!a.is_object() || a.value("fell", true)) continue;
      const double v = fromNullable(a["mean_speed"]);
      if (v > fastest) {
        fastest = v;
        fastest_at = s.speed;
        fastest_rms = fromNullable(a["speed_rms"]);
      }
    }
    md << "\n**Reach:** every desired speed up to " << common::tableNumber(reach, "%.2f")
       << " m/s hops for " << common::tableNumber(study.acceptance.duration, "%.0f")
       << " s without falling; the fastest achieved mean speed of a gait that did not fall is "
       << common::tableNumber(fastest, "%.2f") << " m/s (at ẋ_d = " << common::tableNumber(fastest_at, "%.2f")
       << " m/s, per-hop RMS error " << common::tableNumber(fastest_rms, "%.2f") << " m/s).\n";
    md << "\n![library](library.png)\n";
    common::writeFileAtomic(opt.out + "/library.md", md.str());
    common::writeFileAtomic(opt.out + "/library.dat", dat.str());
    // Achieved against desired speed (the diagonal is perfect tracking), the
    // per-hop RMS error as bars, falls marked; the spectral radius on the
    // right axis where a speed has a period-one cycle, with its interval as
    // bars when it has one, against the line ρ = 1. The key goes below the
    // plot, clear of the points.
    const std::string d = common::gnuplotQuoted(opt.out + "/library.dat");
    std::string gp =
        "set terminal pngcairo size 800,480 font 'Sans,10'\nset output " +
        common::gnuplotQuoted(opt.out + "/library.png") + "\nset grid\nset key below horizontal noenhanced\nset xlabel 'desired speed [m/s]'\n"
        "set ylabel 'achieved mean speed [m/s]'\nset xrange [-0.1:*]\nset yrange [*:*]\n";
    std::string plot = "plot x w l dt 2 lc rgb '#7f7f7f' t 'achieved = desired', " + d +
                       " u 1:($4==0?$2:1/0):3 w yerrorbars pt 7 lc rgb '#1f77b4' "
                       "t 'mean speed, bar = per-hop RMS error', " +
                       d + " u 1:($4==1?$2:1/0) w p pt 2 ps 2 lc rgb '#d62728' t 'fell within 20 s'";
    if (any_rho) {
      gp += "set y2label 'spectral radius'\nset y2tics\nset ytics nomirror\nset y2range [0:*]\n";
      plot += ", " + d + " u 1:5 axes x1y2 w lp pt 5 lc rgb '#2ca02c' t 'spectral radius'";
      if (any_interval)
        plot += ", " + d + " u 1:5:6:7 axes x1y2 w yerrorbars pt 5 lc rgb '#2ca02c' t 'its interval'";
      plot += ", 1 axes x1y2 w l dt 3 lc rgb '#2ca02c' t 'radius 1'";
    }
    std::string err;
    if (!common::runGnuplotScript(gp + plot + "\n", opt.out + "/library.gp", &err))
      std::fprintf(stderr, "study: library plot: %s\n", err.c_str());
  }
  if (!opt.report_only) {  // a re-report leaves the search's checkpoint and timings alone
    checkpoint.save();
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
  return go;
}

}  // namespace hoptune::optimize
