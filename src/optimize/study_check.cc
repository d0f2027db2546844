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
#include "optimize/gait_stability.h"
#include "optimize/study.h"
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

}  // namespace

bool CheckReport::pass() const { return failures() == 0; }

int CheckReport::failures() const {
  return static_cast<int>(std::count_if(rows.begin(), rows.end(), [](const CheckRow& r) { return !r.pass; }));
}

std::string CheckReport::table() const {
  std::ostringstream os;
  os << "| result | study or run | ẋ_d | check | recorded | now |\n|---|---|---|---|---|---|\n";
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& r : rows)
      if (r.pass == (pass == 1))
        os << "| " << (r.pass ? "ok" : "**FAIL**") << " | " << r.study << " | " << r.speed << " | "
           << r.criterion << " | " << r.recorded << " | " << r.now << " |\n";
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
  CheckReport rep;
  auto resolve = [&](const std::string& p) { return opt.resolve ? opt.resolve(p) : p; };
  std::string name = fs::path(dir).filename().string();
  auto add = [&](const std::string& speed, const std::string& what, const std::string& recorded,
                 const std::string& now, bool pass) {
    rep.rows.push_back({name, speed, what, recorded, now, pass});
  };
  Study study;
  sim::ModelParams model;
  json info;
  try {
    study = loadStudy(dir + "/study.yaml", resolve);
    name = study.name;
    model = sim::loadModelParams(resolve(study.model_file));
    info = readJson(dir + "/study_info.json");
  } catch (const std::exception& e) {
    add("-", "results folder readable", "-", e.what(), false);
    return rep;
  }
  const std::string hash_now = sim::modelHash(model);
  const std::string hash_then = info.value("model_hash", "");
  add("-", "model hash unchanged (" + study.model_file + ")", hash_then, hash_now,
      hash_now == hash_then);

  const bool library = study.speeds.size() > 1;
  const auto& ac = study.acceptance;
  auto reproduces = [&](double recorded, double now) {
    if (!std::isfinite(recorded) && !std::isfinite(now)) return true;
    return std::abs(now - recorded) <= ac.reproduce_abs + ac.reproduce_rel * std::abs(recorded);
  };

  struct Item {
    double speed;
    std::string sdir, label;
    json summary;
    controller::FsmParams params;
    std::string error;
    sim::SpeedRun run;
  };
  std::vector<double> speeds = study.speeds;
  if (!opt.speeds.empty()) {
    speeds.clear();
    for (double v : opt.speeds) {
      if (const double* hit = findStudySpeed(study, v))
        speeds.push_back(*hit);
      else
        add(cell(v), "speed is one of the study's", "[" + studySpeedList(study) + "]",
            "not in the study", false);
    }
  }
  std::vector<Item> items;
  for (double v : speeds) {
    Item it;
    it.speed = v;
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    it.label = b;
    it.sdir = library ? dir + "/v_" + it.label : dir;
    try {
      it.summary = readJson(it.sdir + "/summary.json");
      it.params = controller::readFsmParams(it.sdir + "/best_params.yaml");
    } catch (const std::exception& e) {
      it.error = e.what();
    }
    items.push_back(std::move(it));
  }
  if (opt.progress)
    std::fprintf(stderr, "check %s: re-simulating %zu best set(s) for %.0f s\n", name.c_str(),
                 items.size(), ac.duration);
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < static_cast<int>(items.size()); ++k) {
    Item& it = items[k];
    if (!it.error.empty()) continue;
    try {
      it.run = sim::runAtSpeed(model, it.params, it.speed, ac.duration, study.initial, false);
    } catch (const std::exception& e) {
      it.error = e.what();
    }
  }

  for (Item& it : items) {
    if (!it.error.empty()) {
      add(it.label, "best set readable and runnable", "-", it.error, false);
      continue;
    }
    const std::string diff = recordedBestDifference(study, it.summary, it.params);
    const bool same = diff.empty();
    add(it.label, "best_params.yaml = recorded best", "-", same ? "identical" : "differs: " + diff,
        same);

    const sim::GaitMetrics& m = it.run.metrics;
    const double rms = speedRms(it.run.result.summary, it.speed, study.window);
    const bool required = it.speed <= ac.no_fall_up_to;
    add(it.label,
        "no fall in " + cell(ac.duration) + " s" + (required ? "" : " (not required above " +
                                                                       cell(ac.no_fall_up_to) + " m/s)"),
        "-", m.fell ? "fell: " + m.fall_detail : "no fall", !m.fell || !required);
    auto crit = [&](const std::string& what, double value, bool ok) {
      add(it.label, what, "-", cell(value), ok && std::isfinite(value));
    };
    // Beyond the stated reach a fall is allowed, and only reproduction is checked.
    if (required || !m.fell) {
      if (ac.speed_error_max < kInf)
        crit("speed error <= " + cell(ac.speed_error_max) + " m/s", m.speed_error,
             m.speed_error <= ac.speed_error_max);
      if (ac.speed_rms_max < kInf)
        crit("speed RMS <= " + cell(ac.speed_rms_max) + " m/s", rms, rms <= ac.speed_rms_max);
      if (ac.pitch_max < kInf)
        crit("pitch max <= " + cell(ac.pitch_max) + " rad", m.pitch_max, m.pitch_max <= ac.pitch_max);
      if (ac.pitch_min > -kInf)
        crit("pitch min >= " + cell(ac.pitch_min) + " rad", m.pitch_min, m.pitch_min >= ac.pitch_min);
      if (ac.period_min > 0 || ac.period_max < kInf)
        crit("period in [" + cell(ac.period_min) + ", " + cell(ac.period_max) + "] s", m.mean_period,
             m.mean_period >= ac.period_min && m.mean_period <= ac.period_max);
    }
    // Recorded numbers reproduce.
    if (it.summary.contains("acceptance_run")) {
      const json& rec = it.summary["acceptance_run"];
      const std::pair<const char*, double> now[] = {
          {"mean_speed", m.mean_speed},       {"speed_rms", rms},
          {"mean_period", m.mean_period},     {"pitch_min", m.pitch_min},
          {"pitch_max", m.pitch_max},         {"cost_of_transport", m.cost_of_transport},
          {"hops", static_cast<double>(m.hops)}, {"duration", m.duration}};
      for (const auto& [key, value] : now) {
        const double r = num(rec, key);
        add(it.label, std::string("reproduces: ") + key, cell(r), cell(value), reproduces(r, value));
      }
    }
    const double rho_rec = num(it.summary, "spectral_radius");
    const bool want_rho = ac.spectral_radius_max < kInf || std::isfinite(rho_rec);
    if (opt.stability && want_rho && (required || !m.fell)) {
      if (opt.progress)
        std::fprintf(stderr, "check %s: spectral radius at %s m/s\n", name.c_str(), it.label.c_str());
      const GaitStability g = analyzeGait(model, it.params, it.speed, gaitStabilityOptions(study, false));
      const double rho = g.spectral_radius();
      const bool regression = g.method == StabilityMethod::kRegression;
      if (ac.spectral_radius_max < kInf && !ac.radiusRequiredAt(it.speed)) {
        add(it.label,
            "spectral radius bound not required here (acceptance.spectral_radius_except)", "-",
            g.ok ? (regression ? cell(g.regression.radius_upper) + " (90 % upper bound)" : cell(rho))
                 : g.failure,
            true);
      } else if (ac.spectral_radius_max < kInf) {
        if (regression) {
          // The claim is made on the upper end of the bootstrap interval, at
          // a cycle of the averaged map.
          add(it.label, "period-one cycle of the averaged map", "-",
              g.hasCycle(0) ? "yes" : g.noCycleReason(0),
              g.hasCycle(0));
          crit("spectral radius, " + std::to_string(static_cast<int>(std::lround(100 * g.regression.confidence))) +
                   " % upper bound < " + cell(ac.spectral_radius_max),
               g.ok ? g.regression.radius_upper : NAN,
               g.ok && g.regression.radius_upper < ac.spectral_radius_max);
        } else {
          crit("spectral radius < " + cell(ac.spectral_radius_max), rho,
               g.ok && rho < ac.spectral_radius_max);
        }
      }
      if (std::isfinite(rho_rec))
        add(it.label, "reproduces: spectral_radius", cell(rho_rec), g.ok ? cell(rho) : g.failure,
            g.ok && reproduces(rho_rec, rho));
      const double upper_rec = num(it.summary, "spectral_radius_upper");
      if (regression && std::isfinite(upper_rec))
        add(it.label, "reproduces: spectral_radius_upper", cell(upper_rec),
            g.ok ? cell(g.regression.radius_upper) : g.failure,
            g.ok && reproduces(upper_rec, g.regression.radius_upper));
    }
  }
  return rep;
}

}  // namespace hoptune::optimize
