#include "optimize/study_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "optimize/candidate_evaluator.h"
#include "optimize/gait_basin.h"
#include "optimize/gait_stability.h"
#include "optimize/library_transition.h"
#include "optimize/study.h"
#include "optimize/study_acceptance.h"
#include "optimize/study_reports.h"
#include "optimize/study_runner.h"
#include "sim/speed_sweep.h"
#include "common/text.h"

namespace hoptune::optimize {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kInf = 1e300;

// A number in the check table: six significant digits, "–" when not finite.
std::string cell(double v) { return common::tableNumber(v, "%.6g"); }

json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  json j;
  in >> j;
  return j;
}

double num(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

/// A results folder being checked: its study and model, and the rows so far.
struct FolderCheck {
  std::string name;  ///< The study's name; the folder's until study.yaml is read.
  Study study;
  sim::ModelParams model;
  CheckReport report;

  void add(const std::string& speed, const std::string& what, const std::string& recorded,
           const std::string& now, bool pass) {
    report.rows.push_back({name, speed, what, recorded, now, pass});
  }
  /// A criterion's row: `value` must be finite, and `ok`.
  void criterion(const std::string& speed, const std::string& what, double value, bool ok) {
    add(speed, what, "-", cell(value), ok && std::isfinite(value));
  }
  /// Whether `now` reproduces `recorded` within the study's tolerance (two
  /// non-finite numbers agree).
  bool reproduces(double recorded, double now) const {
    const auto& ac = study.acceptance;
    if (!std::isfinite(recorded) && !std::isfinite(now)) return true;
    return std::abs(now - recorded) <= ac.reproduce_abs + ac.reproduce_rel * std::abs(recorded);
  }
};

/// One best set of a folder: its speed, its record and its re-run.
struct CheckedSet {
  double speed = 0;
  std::string label;  ///< The speed as "1.00".
  std::string dir;    ///< Its folder.
  json summary;
  controller::FsmParams params;
  std::string error;  ///< Why it cannot be checked; empty otherwise.
  sim::SpeedRun run;
  std::vector<PushRecovery> pushes;  ///< One per acceptance.push_recovery entry.
  /// The study's start set at the speed, re-run when acceptance.beat_start
  /// asks for it.
  sim::SpeedRun start_run;
  std::string start_error;
};

/// Reads the folder's study, model and study_info.json, and adds the row of
/// the model's hash; on failure adds a failing row and returns false.
bool readFolder(const std::string& dir, const CheckOptions& opt, FolderCheck& fc) {
  auto resolve = [&](const std::string& p) { return opt.resolve ? opt.resolve(p) : p; };
  json info;
  try {
    fc.study = loadStudy(dir + "/study.yaml", resolve);
    fc.name = fc.study.name;
    fc.model = sim::loadModelParams(resolve(fc.study.model_file));
    info = readJson(dir + "/study_info.json");
  } catch (const std::exception& e) {
    fc.add("-", "results folder readable", "-", e.what(), false);
    return false;
  }
  const std::string hash_now = sim::modelHash(fc.model);
  const std::string hash_then = info.value("model_hash", "");
  fc.add("-", "model hash unchanged (" + fc.study.model_file + ")", hash_then, hash_now,
         hash_now == hash_then);
  return true;
}

/// The study's speeds that opt.speeds selects (all when empty); a failing
/// row for each selected speed the study lacks.
std::vector<double> checkedSpeeds(const CheckOptions& opt, FolderCheck& fc) {
  if (opt.speeds.empty()) return fc.study.speeds;
  std::vector<double> speeds;
  for (double v : opt.speeds) {
    if (const double* hit = findStudySpeed(fc.study, v))
      speeds.push_back(*hit);
    else
      fc.add(cell(v), "speed is one of the study's", "[" + studySpeedList(fc.study) + "]",
             "not in the study", false);
  }
  return speeds;
}

/// Reads the record and best set of each speed, then re-runs them for the
/// acceptance duration, in parallel.
std::vector<CheckedSet> runBestSets(const std::string& dir, const std::vector<double>& speeds,
                                    const CheckOptions& opt, const FolderCheck& fc) {
  const bool library = fc.study.speeds.size() > 1;
  std::vector<CheckedSet> sets;
  for (double v : speeds) {
    CheckedSet set;
    set.speed = v;
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    set.label = b;
    set.dir = library ? dir + "/" + speedDirName(v) : dir;
    try {
      set.summary = readJson(set.dir + "/summary.json");
      set.params = controller::readFsmParams(set.dir + "/best_params.yaml");
    } catch (const std::exception& e) {
      set.error = e.what();
    }
    sets.push_back(std::move(set));
  }
  const auto& ac = fc.study.acceptance;
  if (opt.progress)
    std::fprintf(stderr, "check %s: re-simulating %zu best set(s) for %.0f s\n", fc.name.c_str(),
                 sets.size(), ac.duration);
  // acceptance.beat_start: the study's start set runs beside each best set.
  controller::FsmParams start;
  std::string start_error;
  const bool with_start = !ac.beat_start.empty();
  if (with_start) {
    try {
      start = controller::readFsmParams(opt.resolve ? opt.resolve(fc.study.start_file)
                                                    : fc.study.start_file);
    } catch (const std::exception& e) {
      start_error = e.what();
    }
  }
  const int n = static_cast<int>(sets.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < (with_start ? 2 * n : n); ++k) {
    CheckedSet& set = sets[k % n];
    if (!set.error.empty()) continue;
    const bool is_start = k >= n;
    if (is_start && !start_error.empty()) {
      set.start_error = start_error;
      continue;
    }
    try {
      (is_start ? set.start_run : set.run) =
          sim::runAtSpeed(fc.model, is_start ? start : set.params, set.speed, ac.duration,
                          fc.study.initial, false);
      // acceptance.push_recovery: the best set again, with each push.
      if (!is_start)
        for (const PushRecoverySpec& p : ac.push_recovery)
          set.pushes.push_back(
              runPushRecovery(fc.model, set.params, set.speed, ac.duration, fc.study.initial, p));
    } catch (const std::exception& e) {
      (is_start ? set.start_error : set.error) = e.what();
    }
  }
  return sets;
}

/// The acceptance criteria of the study that are set, on the re-run.
void checkCriteria(const CheckedSet& set, double rms, FolderCheck& fc) {
  const auto& ac = fc.study.acceptance;
  const sim::GaitMetrics& m = set.run.metrics;
  if (ac.speed_error_max < kInf) {
    // Over the scored hops, as the criterion is stated (the run's metrics
    // keep their own window of 6 for the recorded numbers).
    const double error = std::abs(meanHopSpeed(set.run.result.summary, fc.study.window) - set.speed);
    fc.criterion(set.label,
                 "speed error (mean of the last " + std::to_string(fc.study.window) +
                     " hops) <= " + cell(ac.speed_error_max) + " m/s",
                 error, error <= ac.speed_error_max);
  }
  if (ac.speed_rms_max < kInf)
    fc.criterion(set.label, "speed RMS <= " + cell(ac.speed_rms_max) + " m/s", rms,
                 rms <= ac.speed_rms_max);
  if (ac.pitch_max < kInf)
    fc.criterion(set.label, "pitch max <= " + cell(ac.pitch_max) + " rad", m.pitch_max,
                 m.pitch_max <= ac.pitch_max);
  if (ac.pitch_min > -kInf)
    fc.criterion(set.label, "pitch min >= " + cell(ac.pitch_min) + " rad", m.pitch_min,
                 m.pitch_min >= ac.pitch_min);
  if (ac.period_min > 0 || ac.period_max < kInf)
    fc.criterion(set.label, "period in [" + cell(ac.period_min) + ", " + cell(ac.period_max) + "] s",
                 m.mean_period, m.mean_period >= ac.period_min && m.mean_period <= ac.period_max);
}

/// acceptance.push_recovery: one row per push at this speed.
void checkPushRecovery(const CheckedSet& set, FolderCheck& fc) {
  for (const PushRecovery& p : set.pushes) {
    const std::string what = "survives " + p.push + "; every hop within " +
                             cell(p.spec.speed_tolerance) + " m/s of ẋ_d from " +
                             std::to_string(p.spec.recovery_hops) + " hops after it";
    std::string now;
    if (p.applied) now = "push at " + cell(p.push_start) + " s; ";
    now += p.pass ? "worst " + cell(p.worst_error) + " m/s over " + std::to_string(p.judged) + " hops"
                  : p.reason;
    // The same hops of the unpushed acceptance run tell a gait that does
    // not recover from one that does not track ẋ_d in the first place.
    const double plain = worstSpeedError(set.run.result.summary, set.speed, p.first_judged);
    if (p.first_judged >= 0 && std::isfinite(plain))
      now += "; unpushed run: worst " + cell(plain) + " m/s over the same hops";
    fc.add(set.label, what, "-", now, p.pass);
  }
}

/// The recorded acceptance run's numbers, against the re-run's.
void checkRecordedMetrics(const CheckedSet& set, double rms, FolderCheck& fc) {
  if (!set.summary.contains("acceptance_run")) return;
  const json& rec = set.summary["acceptance_run"];
  const sim::GaitMetrics& m = set.run.metrics;
  const std::pair<const char*, double> now[] = {
      {"mean_speed", m.mean_speed},       {"speed_rms", rms},
      {"mean_period", m.mean_period},     {"pitch_min", m.pitch_min},
      {"pitch_max", m.pitch_max},         {"cost_of_transport", m.cost_of_transport},
      {"hops", static_cast<double>(m.hops)}, {"duration", m.duration}};
  for (const auto& [key, value] : now) {
    const double r = num(rec, key);
    fc.add(set.label, std::string("reproduces: ") + key, cell(r), cell(value),
           fc.reproduces(r, value));
  }
}

/// acceptance.spectral_radius_max on the recomputed gait `g`: on the
/// radius (Newton), or on the upper end of the bootstrap interval at a
/// cycle of the averaged map (regression); reported only at a speed the
/// study excepts.
void checkRadiusBound(const CheckedSet& set, const GaitStability& g, FolderCheck& fc) {
  const auto& ac = fc.study.acceptance;
  if (!(ac.spectral_radius_max < kInf)) return;
  const double rho = g.spectral_radius();
  const bool regression = g.method == StabilityMethod::kRegression;
  if (!ac.radiusRequiredAt(set.speed)) {
    fc.add(set.label,
           "spectral radius bound not required here (acceptance.spectral_radius_except)", "-",
           g.ok ? (regression ? cell(g.regression.radius_upper) + " (90 % upper bound)" : cell(rho))
                : g.failure,
           true);
  } else if (regression) {
    fc.add(set.label, "period-one cycle of the averaged map", "-",
           g.hasCycle(0) ? "yes" : g.noCycleReason(0), g.hasCycle(0));
    fc.criterion(set.label,
                 "spectral radius, " +
                     std::to_string(static_cast<int>(std::lround(100 * g.regression.confidence))) +
                     " % upper bound < " + cell(ac.spectral_radius_max),
                 g.ok ? g.regression.radius_upper : NAN,
                 g.ok && g.regression.radius_upper < ac.spectral_radius_max);
  } else {
    fc.criterion(set.label, "spectral radius < " + cell(ac.spectral_radius_max), rho,
                 g.ok && rho < ac.spectral_radius_max);
  }
}

/// The recomputed spectral radius: its bound, and the recorded radius (and
/// upper end of its interval) reproduced.
GaitStability checkRadius(const CheckedSet& set, const CheckOptions& opt, FolderCheck& fc) {
  if (opt.progress)
    std::fprintf(stderr, "check %s: spectral radius at %s m/s\n", fc.name.c_str(), set.label.c_str());
  const GaitStability g =
      analyzeGait(fc.model, set.params, set.speed, gaitStabilityOptions(fc.study, false));
  const double rho = g.spectral_radius();
  checkRadiusBound(set, g, fc);
  const double rho_rec = num(set.summary, "spectral_radius");
  if (std::isfinite(rho_rec))
    fc.add(set.label, "reproduces: spectral_radius", cell(rho_rec), g.ok ? cell(rho) : g.failure,
           g.ok && fc.reproduces(rho_rec, rho));
  const double upper_rec = num(set.summary, "spectral_radius_upper");
  if (g.method == StabilityMethod::kRegression && std::isfinite(upper_rec))
    fc.add(set.label, "reproduces: spectral_radius_upper", cell(upper_rec),
           g.ok ? cell(g.regression.radius_upper) : g.failure,
           g.ok && fc.reproduces(upper_rec, g.regression.radius_upper));
  return g;
}

/// The Monte-Carlo basin (study.basin): the recorded share of returned
/// starts against acceptance.basin_returned_min, and the first
/// basin.check_starts starts re-run around the recomputed gait `g`, each of
/// which must end in the class the record gives it (the starts are seeded
/// per index, so they are the record's first ones), with the sample's share
/// against acceptance.basin_check_returned_min.
void checkBasin(const CheckedSet& set, const GaitStability& g, const CheckOptions& opt,
                FolderCheck& fc) {
  const Study& study = fc.study;
  const auto& ac = study.acceptance;
  const json basin = set.summary.value("basin", json::object());
  if (basin.contains("skipped") || !basin.contains("returned")) {
    fc.add(set.label, "basin recorded", "-",
           basin.contains("skipped") ? "skipped: " + basin["skipped"].get<std::string>()
                                     : "summary.json has no basin",
           false);
    return;
  }
  const double recorded = num(basin["returned"], "fraction");
  if (ac.basin_returned_min > 0)
    fc.add(set.label,
           "basin: returned share of " + std::to_string(study.basin.starts) + " starts >= " +
               cell(ac.basin_returned_min) + " (recorded)",
           cell(recorded), cell(recorded), recorded >= ac.basin_returned_min);
  json record;
  try {
    record = readJson(set.dir + "/stability/stability.json").at("basin_monte_carlo").at("points");
  } catch (const std::exception& e) {
    fc.add(set.label, "basin record readable", "-", e.what(), false);
    return;
  }
  const int n = std::min<int>(study.basin.check_starts > 0 ? study.basin.check_starts : study.basin.starts,
                              static_cast<int>(record.size()));
  if (opt.progress)
    std::fprintf(stderr, "check %s: basin at %s m/s, the first %d starts\n", fc.name.c_str(),
                 set.label.c_str(), n);
  if (!g.ok || !g.hasCycle(study.stability.residual_max)) {
    fc.add(set.label, "basin: the gait has a cycle to return to", "-",
           g.ok ? g.noCycleReason(study.stability.residual_max) : g.failure, false);
    return;
  }
  const poincare::AttractorBasin b =
      runGaitBasin(fc.model, set.params, set.speed, study.stability.accuracy, g,
                   study.basin.options(n), study.basin.envelope_margin)
          .basin;
  int differ = 0, returned = 0;
  std::string first;
  for (int i = 0; i < n; ++i) {
    const poincare::BasinStart& now = b.starts[static_cast<std::size_t>(i)];
    const json& was = record[static_cast<std::size_t>(i)];
    returned += now.outcome == poincare::Outcome::kReturned;
    const bool same = was.value("outcome", "") == poincare::toString(now.outcome) &&
                      was.value("period", -1) == now.period;
    if (!same && differ++ == 0)
      first = "start " + std::to_string(i) + ": recorded " + was.value("outcome", "?") + ", now " +
              poincare::toString(now.outcome) +
              (now.outcome == poincare::Outcome::kFell ? " (" + now.failure + ")" : "");
  }
  fc.add(set.label, "reproduces: basin outcomes of the first " + std::to_string(n) + " starts",
         "-", differ == 0 ? "identical" : std::to_string(differ) + " differ; " + first, differ == 0);
  if (ac.basin_check_returned_min > 0) {
    const double share = n > 0 ? static_cast<double>(returned) / n : NAN;
    fc.criterion(set.label,
                 "basin: returned share of the first " + std::to_string(n) + " starts >= " +
                     cell(ac.basin_check_returned_min),
                 share, share >= ac.basin_check_returned_min);
  }
}

/// Every row of one best set: readable, the recorded best, no fall, the
/// criteria, the recorded numbers, and the spectral radius.
/// Whether check row `criterion` belongs to the stated shortfall criterion
/// `name` (reproduction rows never do).
bool rowOfCriterion(const std::string& criterion, const std::string& name) {
  auto starts = [&](const char* p) { return criterion.rfind(p, 0) == 0; };
  if (name == "speed_error") return starts("speed error");
  if (name == "push_recovery") return starts("survives ");
  if (name == "basin") return starts("basin: returned share");
  if (name == "spectral_radius") return starts("spectral radius");
  return false;
}

/// acceptance.shortfall: the failing rows of a criterion stated as a
/// speed's known shortfall become warnings that say so.
void excuseShortfall(const CheckedSet& set, std::size_t first_row, FolderCheck& fc) {
  const AcceptanceSpec::Shortfall* sf = fc.study.acceptance.shortfallAt(set.speed);
  if (sf == nullptr) return;
  for (std::size_t i = first_row; i < fc.report.rows.size(); ++i) {
    CheckRow& r = fc.report.rows[i];
    if (r.pass || r.speed != set.label) continue;
    for (const std::string& c : sf->criteria)
      if (rowOfCriterion(r.criterion, c)) {
        r.pass = true;
        r.warning = true;
        r.now += " (known shortfall, acceptance.shortfall: " + sf->reason + ")";
        break;
      }
  }
}

void checkBestSetRows(const CheckedSet& set, const CheckOptions& opt, FolderCheck& fc);

void checkBestSet(const CheckedSet& set, const CheckOptions& opt, FolderCheck& fc) {
  const std::size_t first = fc.report.rows.size();
  checkBestSetRows(set, opt, fc);
  excuseShortfall(set, first, fc);
}

void checkBestSetRows(const CheckedSet& set, const CheckOptions& opt, FolderCheck& fc) {
  if (!set.error.empty()) {
    fc.add(set.label, "best set readable and runnable", "-", set.error, false);
    return;
  }
  const std::string diff = recordedBestDifference(fc.study, set.summary, set.params);
  fc.add(set.label, "best_params.yaml = recorded best", "-",
         diff.empty() ? "identical" : "differs: " + diff, diff.empty());
  // An infeasible best is a result a reader must be told of, not a broken
  // one: it reproduces, and the acceptance criteria below judge the gait.
  json summary = set.summary;
  if (summary.contains("best") && summary["best"].is_object() && !summary["best"].contains("violations") &&
      summary["best"].contains("eval") && summary["best"]["eval"].is_number_integer()) {
    std::ifstream in(set.dir + "/history.csv");
    std::ostringstream text;
    text << in.rdbuf();
    summary["best"]["violations"] =
        violationsFromHistory(text.str(), summary["best"]["eval"].get<int>());
  }
  if (const std::string note = infeasibleNote(summary); !note.empty()) {
    fc.add(set.label, "search's best set meets the study's constraints", "infeasible", note, true);
    fc.report.rows.back().warning = true;
  }
  const auto& ac = fc.study.acceptance;
  const sim::GaitMetrics& m = set.run.metrics;
  const double rms = speedRms(set.run.result.summary, set.speed, fc.study.window);
  const bool required = set.speed <= ac.no_fall_up_to;
  fc.add(set.label,
         "no fall in " + cell(ac.duration) + " s" +
             (required ? "" : " (not required above " + cell(ac.no_fall_up_to) + " m/s)"),
         "-", m.fell ? "fell: " + m.fall_detail : "no fall", !m.fell || !required);
  // Beyond the stated reach a fall is allowed, and only reproduction is checked.
  if (required || !m.fell) checkCriteria(set, rms, fc);
  if (required || !m.fell) checkPushRecovery(set, fc);
  if (required && !ac.beat_start.empty()) {
    if (!set.start_error.empty())
      fc.add(set.label, "start set runnable (acceptance.beat_start)", "-", set.start_error, false);
    else
      for (const BeatStartRow& b : beatStartRows(fc.study, set.start_run, set.run))
        fc.add(set.label, "beats the start set over " + cell(ac.duration) + " s: " + b.name,
               std::isfinite(b.start) ? cell(b.start) + " (start)" : "start fell",
               std::isfinite(b.best) ? cell(b.best) : "fell", b.beaten);
  }
  checkRecordedMetrics(set, rms, fc);
  const bool want_rho =
      ac.spectral_radius_max < kInf || std::isfinite(num(set.summary, "spectral_radius"));
  const bool want_basin = fc.study.basin.starts > 0;
  if (opt.stability && (want_rho || want_basin) && (required || !m.fell)) {
    const GaitStability g = checkRadius(set, opt, fc);
    if (want_basin) checkBasin(set, g, opt, fc);
  }
}

/// acceptance.transition: the library's sets scheduled over the profile
/// must not fall. Checked with the item of the study's first speed, so that
/// the shards of `hoptune check` hold it exactly once.
void checkTransition(const std::string& dir, const CheckOptions& opt, FolderCheck& fc) {
  const TransitionSpec& spec = fc.study.acceptance.transition;
  if (!spec.enabled || fc.study.speeds.empty()) return;
  if (!opt.speeds.empty() && std::find(opt.speeds.begin(), opt.speeds.end(),
                                       fc.study.speeds.front()) == opt.speeds.end())
    return;
  if (opt.progress)
    std::fprintf(stderr, "check %s: speed transition over %.0f s\n", fc.name.c_str(), spec.duration);
  std::string now;
  bool pass = false;
  try {
    const sim::SimulateOutcome out = runLibraryTransition(dir, fc.study, fc.model, opt.resolve);
    now = sim::trackingSummaryLine(*out.tracking);
    pass = !out.tracking->fell;
  } catch (const std::exception& e) {
    now = std::string("cannot run: ") + e.what();
  }
  fc.add("-", transitionCriterion(spec), "-", now, pass);
}

}  // namespace

bool CheckReport::pass() const { return failures() == 0; }

int CheckReport::failures() const {
  return static_cast<int>(std::count_if(rows.begin(), rows.end(), [](const CheckRow& r) { return !r.pass; }));
}

int CheckReport::warnings() const {
  return static_cast<int>(
      std::count_if(rows.begin(), rows.end(), [](const CheckRow& r) { return r.pass && r.warning; }));
}

std::string CheckReport::table() const {
  std::ostringstream os;
  os << "| result | study or run | ẋ_d | check | recorded | now |\n|---|---|---|---|---|---|\n";
  // 0: failures, 1: warnings, 2: the rows that pass.
  auto group = [](const CheckRow& r) { return !r.pass ? 0 : (r.warning ? 1 : 2); };
  for (int g = 0; g < 3; ++g)
    for (const auto& r : rows)
      if (group(r) == g)
        os << "| " << (g == 0 ? "**FAIL**" : (g == 1 ? "warn" : "ok")) << " | " << r.study
           << " | " << r.speed << " | " << r.criterion << " | " << r.recorded << " | " << r.now
           << " |\n";
  return os.str();
}

std::vector<std::string> findStudyResults(const std::string& root) {
  std::vector<std::string> out;
  if (!fs::exists(root)) return out;
  if (fs::exists(fs::path(root) / "study.yaml")) return {root};
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    if (it->is_directory() && fs::exists(it->path() / "study.yaml")) {
      out.push_back(it->path().string());
      it.disable_recursion_pending();
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<double> studyResultSpeeds(const std::string& dir,
                                      const std::function<std::string(const std::string&)>& resolve) {
  try {
    return loadStudy(dir + "/study.yaml", resolve).speeds;
  } catch (const std::exception&) {
    return {};
  }
}

std::vector<CheckItem> checkShard(const std::vector<std::string>& dirs, int index, int count,
                                  const std::function<std::string(const std::string&)>& resolve) {
  if (count < 1 || index < 0 || index >= count)
    throw std::invalid_argument("check shard " + std::to_string(index + 1) + "/" +
                                std::to_string(count) + ": the shard must be in 1.." +
                                std::to_string(std::max(count, 1)));
  std::vector<CheckItem> all;
  for (const auto& d : dirs) {
    const std::vector<double> speeds = studyResultSpeeds(d, resolve);
    if (speeds.empty()) all.push_back({d, NAN});
    for (double v : speeds) all.push_back({d, v});
  }
  std::vector<CheckItem> mine;
  for (size_t i = 0; i < all.size(); ++i)
    if (static_cast<int>(i % count) == index) mine.push_back(all[i]);
  return mine;
}

CheckReport checkStudyResults(const std::string& dir, const CheckOptions& opt) {
  FolderCheck fc;
  fc.name = fs::path(dir).filename().string();
  if (!readFolder(dir, opt, fc)) return fc.report;
  const std::vector<double> speeds = checkedSpeeds(opt, fc);
  for (const CheckedSet& set : runBestSets(dir, speeds, opt, fc)) checkBestSet(set, opt, fc);
  checkTransition(dir, opt, fc);
  return fc.report;
}

}  // namespace hoptune::optimize
