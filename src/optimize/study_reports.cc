#include "optimize/study_reports.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/exact_number.h"
#include "common/json_number.h"
#include "common/text.h"
#include "optimize/candidate_evaluator.h"
#include "sim/run_output.h"

namespace hoptune::optimize {
namespace {

using common::tableNumber;
using nlohmann::json;

/// A number of summary.json, which holds NaN as null, as a double.

/// `object[key]` as a double; NaN when `object` is not an object or has no
/// such key.
double numberAt(const json& object, const char* key) {
  return object.is_object() && object.contains(key) ? common::numberOrNaN(object[key]) : NAN;
}

/// A number for a gnuplot script.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// The metrics of an acceptance run as summary.json records them.
json runMetrics(const sim::SpeedRun& r, int window) {
  json j = sim::metricsJson(r.metrics);
  j["speed_rms"] = common::jsonNumber(speedRms(r.result.summary, r.desired_speed, window));
  return j;
}

/// Whether an evaluation met every constraint without failing.
bool feasible(const EvaluationRecord& r) {
  for (double g : r.constraints)
    if (g > 0) return false;
  return !r.failed;
}

// ---------------------------------------------------------------------------
// comparison.md

/// One row of comparison.md's run metrics: its name, printf format, and its
/// value in an acceptance run scored over the last `window` hops.
struct MetricRow {
  const char* name;
  const char* format;
  double (*value)(const sim::SpeedRun& run, int window);
};

constexpr MetricRow kMetricRows[] = {
    {"hops", "%.0f", [](const sim::SpeedRun& r, int) { return double(r.metrics.hops); }},
    {"mean speed [m/s]", "%.3f",
     [](const sim::SpeedRun& r, int w) { return meanHopSpeed(r.result.summary, w); }},
    {"speed RMS error [m/s]", "%.3f",
     [](const sim::SpeedRun& r, int w) { return speedRms(r.result.summary, r.desired_speed, w); }},
    {"hop-to-hop variation [m/s + rad]", "%.3f",
     [](const sim::SpeedRun& r, int w) { return hopVariation(r.result.summary, w); }},
    {"hop period [s]", "%.3f", [](const sim::SpeedRun& r, int) { return r.metrics.mean_period; }},
    {"pitch min [deg]", "%.1f",
     [](const sim::SpeedRun& r, int) { return r.metrics.pitch_min * 180 / M_PI; }},
    {"pitch max [deg]", "%.1f",
     [](const sim::SpeedRun& r, int) { return r.metrics.pitch_max * 180 / M_PI; }},
    {"cost of transport", "%.2f",
     [](const sim::SpeedRun& r, int) { return r.metrics.cost_of_transport; }},
    {"supply energy per hop [J]", "%.0f",
     [](const sim::SpeedRun& r, int) { return r.metrics.supply_energy_per_hop; }},
};

/// A row of a two-column (start, tuned) Markdown table.
std::string tableRow(const std::string& name, const std::string& start, const std::string& tuned) {
  return "| " + name + " | " + start + " | " + tuned + " |\n";
}

/// How an acceptance run ended.
std::string runOutcome(const sim::SpeedRun& r) {
  return r.metrics.fell ? "fell: " + r.metrics.fall_detail : std::string("no fall");
}

/// A radius cell: the radius and its interval, or "– (why there is none)".
std::string radiusCell(const ClaimedRadius& c) {
  if (!c.note.empty()) return "– (" + c.note + ")";
  return tableNumber(c.radius) + (std::isfinite(c.upper) ? " [" + tableNumber(c.lower) + ", " +
                                                               tableNumber(c.upper) + "]"
                                                         : "");
}

/// "k of n (p %, [lo, hi] %)" of a summary's "basin" share, or why there
/// is none.
std::string sharePercent(const json& share) {
  return std::to_string(share.at("count").get<int>()) + " of " +
         std::to_string(share.at("of").get<int>()) + " (" +
         tableNumber(100 * share.at("fraction").get<double>(), "%.0f") + " %, [" +
         tableNumber(100 * share.at("lower").get<double>(), "%.0f") + ", " +
         tableNumber(100 * share.at("upper").get<double>(), "%.0f") + "] %)";
}

std::string basinCell(const json& basin) {
  if (basin.contains("skipped")) return "– (" + basin["skipped"].get<std::string>() + ")";
  std::string cell = sharePercent(basin.at("returned"));
  if (!basin.at("orbits").empty()) {
    cell += "; other orbits:";
    for (const auto& o : basin["orbits"])
      cell += " period " + std::to_string(o.at("period").get<int>()) + " (" +
              std::to_string(o.at("starts").get<int>()) + " starts, mean ẋ " +
              tableNumber(common::numberOrNaN(o.at("mean_xd")), "%.2f") + " m/s)";
  }
  return cell;
}

/// library.md's section of the basins (when the study has one): per speed
/// the returned share and the other outcomes, so that no start ending on
/// another periodic orbit goes unnoticed.
std::string libraryBasinSection(const Study& study, const std::vector<SpeedOutcome>& speeds) {
  if (study.basin.starts == 0) return "";
  std::vector<const SpeedOutcome*> order;
  for (const auto& s : speeds) order.push_back(&s);
  std::stable_sort(order.begin(), order.end(),
                   [](const SpeedOutcome* a, const SpeedOutcome* b) { return a->speed < b->speed; });
  std::ostringstream md;
  md << "\n## Basins (Monte Carlo)\n\n" << study.basin.starts << " seeded starts per speed, uniform within "
     << poincare::formatSpread(study.basin.spread) << " of the analysed section point, "
     << study.basin.strides << " strides each (returned: within " << tableNumber(study.basin.return_tolerance, "%g")
     << " of the scales; intervals: Wilson 95 %). Each speed's stability/stability.md lists its starts' classes.\n\n"
     << (study.basin.envelope_margin > 0
             ? "The returned tolerance is raised to " + tableNumber(study.basin.envelope_margin, "%g") +
                   " × each gait's own excursion over 8 unperturbed strides where that is larger "
                   "(column 'tolerance').\n\n"
             : std::string())
     << "| ẋ_d [m/s] | returned | other periodic orbit | wandering | fell | tolerance |\n|---|---|---|---|---|---|\n";
  for (const SpeedOutcome* s : order) {
    if (!s->summary.contains("basin")) continue;
    const json& b = s->summary["basin"];
    md << "| " << tableNumber(s->speed, "%.2f") << " | ";
    if (b.contains("skipped")) {
      md << basinCell(b) << " | | | | |\n";
      continue;
    }
    md << sharePercent(b["returned"]) << " | " << sharePercent(b["periodic"]);
    for (const auto& o : b["orbits"])
      md << "; period " << o["period"].get<int>() << ": " << o["starts"].get<int>() << " (mean ẋ "
         << tableNumber(common::numberOrNaN(o["mean_xd"]), "%.2f") << " m/s)";
    md << " | " << sharePercent(b["wandering"]) << " | " << sharePercent(b["fell"]) << " | "
       << tableNumber(b.contains("return_tolerance") ? common::numberOrNaN(b["return_tolerance"]) : NAN, "%.3g")
       << " |\n";
  }
  return md.str();
}

/// The table of the start set's and the best set's costs, runs and radii.
std::string comparisonTable(const Study& study, const json& summary, const AcceptanceResult& a) {
  std::string md = "| | start | tuned |\n|---|---|---|\n";
  md += tableRow("study cost (penalized)", tableNumber(common::numberOrNaN(summary.at("start").at("penalized"))),
                 tableNumber(common::numberOrNaN(summary.at("best").at("penalized"))));
  md += tableRow("outcome", runOutcome(a.start_run), runOutcome(a.best_run));
  for (const MetricRow& m : kMetricRows)
    md += tableRow(m.name, tableNumber(m.value(a.start_run, study.window), m.format),
                   tableNumber(m.value(a.best_run, study.window), m.format));
  if (a.stability)
    md += tableRow("spectral radius" +
                       std::string(study.stability.method == StabilityMethod::kRegression
                                       ? " (regression; tuned: with its bootstrap interval)"
                                       : ""),
                   radiusCell(a.start), radiusCell(a.best));
  if (summary.contains("basin")) md += tableRow("basin (Monte Carlo): returned", "–", basinCell(summary["basin"]));
  return md;
}

/// The table of the tuned parameters: start and tuned values, bounds, scale.
std::string tunedValuesTable(const Study& study, const controller::FsmParams& start,
                             const std::vector<double>& best_values) {
  const std::vector<double> start_values = tunedValues(study, start);
  std::ostringstream md;
  md << "| parameter | start | tuned | bounds | scale |\n|---|---|---|---|---|\n";
  for (size_t i = 0; i < study.parameters.size(); ++i) {
    const auto& p = study.parameters[i];
    md << "| " << p.key << " | " << tableNumber(start_values[i], "%.5g") << " | "
       << tableNumber(best_values[i], "%.5g") << " | [" << tableNumber(p.lower, "%.4g") << ", "
       << tableNumber(p.upper, "%.4g") << "] | " << (p.log_scale ? "log" : "linear") << " |\n";
  }
  return md.str();
}

// ---------------------------------------------------------------------------
// library.md

/// What the library reports of one speed, read from its summary.json.
struct LibraryRow {
  double speed = 0;
  bool has_run = false;  ///< Whether summary.json has an acceptance run.
  bool fell = false;
  double mean_speed = NAN, speed_rms = NAN, period = NAN, pitch_min = NAN, pitch_max = NAN;
  double cost_of_transport = NAN;
  double radius = NAN;  ///< NaN without a cycle.
  bool has_interval = false;  ///< Whether summary.json records an interval.
  double lower = NAN, upper = NAN;
  const json* first_cloud = nullptr;  ///< spectral_radius_first_cloud, if recorded.
};

/// The row of one speed; `first_cloud` points into `s`.
LibraryRow libraryRow(const SpeedOutcome& s) {
  LibraryRow row;
  row.speed = s.speed;
  const json& a = s.summary.contains("acceptance_run") ? s.summary["acceptance_run"] : json();
  row.has_run = a.is_object();
  row.fell = row.has_run && a.value("fell", true);
  row.mean_speed = numberAt(a, "mean_speed");
  row.speed_rms = numberAt(a, "speed_rms");
  row.period = numberAt(a, "mean_period");
  row.pitch_min = numberAt(a, "pitch_min");
  row.pitch_max = numberAt(a, "pitch_max");
  row.cost_of_transport = numberAt(a, "cost_of_transport");
  row.radius = numberAt(s.summary, "spectral_radius");
  row.has_interval = s.summary.contains("spectral_radius_upper");
  row.lower = numberAt(s.summary, "spectral_radius_lower");
  row.upper = numberAt(s.summary, "spectral_radius_upper");
  if (s.summary.contains("spectral_radius_first_cloud"))
    row.first_cloud = &s.summary["spectral_radius_first_cloud"];
  return row;
}

/// The rows of `speeds`, in their order (the order they were tuned in).
std::vector<LibraryRow> libraryRows(const std::vector<SpeedOutcome>& speeds) {
  std::vector<LibraryRow> rows;
  for (const auto& s : speeds) rows.push_back(libraryRow(s));
  return rows;
}

/// `rows` in ascending order of speed (stable on ties): the order of the
/// table, the data and the reach, whatever order the speeds were tuned in.
std::vector<LibraryRow> bySpeed(std::vector<LibraryRow> rows) {
  std::stable_sort(rows.begin(), rows.end(),
                   [](const LibraryRow& a, const LibraryRow& b) { return a.speed < b.speed; });
  return rows;
}

/// The title, the introduction and the table's header of library.md.
std::string libraryHeader(const Study& study) {
  std::ostringstream md;
  md << "# Gait library: " << study.name << "\n\nOne tuned set per desired speed ("
     << study.algorithm.name << ", " << study.algorithm.max_evaluations << " evaluations each"
     << (!study.start_library.empty()
             ? ", each speed started from the set for it of `" + study.start_library + "`"
         : study.warm_start
             ? ", each speed started from the best set of the nearest speed tuned before it"
             : std::string())
     << "). Acceptance runs of " << tableNumber(study.acceptance.duration, "%.0f") << " s.\n\n"
     << "| ẋ_d [m/s] | outcome | mean speed [m/s] | speed RMS [m/s] | period [s] | pitch [deg] "
        "| CoT | "
     << (study.stability.method == StabilityMethod::kRegression
             ? "spectral radius [" +
                   tableNumber(100 * study.stability.regression.confidence, "%.0f") +
                   " % interval], reduced map"
             : std::string("spectral radius"))
     << " | folder |\n|---|---|---|---|---|---|---|---|---|\n";
  return md.str();
}

/// The table row of one speed, linking its comparison.md.
std::string libraryTableRow(const LibraryRow& r) {
  const bool cycle = std::isfinite(r.radius);
  const std::string folder = speedDirName(r.speed);
  std::ostringstream md;
  md << "| " << tableNumber(r.speed, "%.2f") << " | "
     << (r.has_run ? (r.fell ? "fell" : "no fall") : "–") << " | "
     << tableNumber(r.mean_speed, "%.3f") << " | " << tableNumber(r.speed_rms, "%.3f") << " | "
     << tableNumber(r.period, "%.3f") << " | " << tableNumber(r.pitch_min * 180 / M_PI, "%.1f")
     << " … " << tableNumber(r.pitch_max * 180 / M_PI, "%.1f") << " | "
     << tableNumber(r.cost_of_transport, "%.2f") << " | " << tableNumber(r.radius, "%.3f")
     << (r.has_interval && cycle
             ? " [" + tableNumber(r.lower, "%.2f") + ", " + tableNumber(r.upper, "%.2f") + "]"
             : std::string())
     << (r.first_cloud && cycle ? " ¹" : "") << " | [" << folder << "](" << folder
     << "/comparison.md) |\n";
  return md.str();
}

/// The footnote on the radii from a second, larger cloud, with what the
/// first said; empty when there is none.
std::string secondCloudNote(const Study& study, const std::vector<LibraryRow>& rows) {
  std::string second;
  for (const LibraryRow& r : rows) {
    if (!r.first_cloud) continue;
    const json& f = *r.first_cloud;
    second += (second.empty() ? "" : "; ") + tableNumber(r.speed, "%.2f") + " m/s: " +
              tableNumber(common::numberOrNaN(f["spectral_radius"]), "%.3f") + " [" +
              tableNumber(common::numberOrNaN(f["lower"]), "%.2f") + ", " +
              tableNumber(common::numberOrNaN(f["upper"]), "%.2f") + "] with " +
              std::to_string(f["pairs"].get<int>()) + " pairs";
  }
  if (second.empty()) return "";
  return "\n¹ From a second cloud of " + std::to_string(study.stability.pairs_undecided) +
         " pairs (`stability.pairs_undecided`), run because the first cloud's interval "
         "contained 1: " +
         second + ".\n";
}

/// The reach, stated plainly: the highest speed up to which no gait fell
/// (`by_speed` ascending), and the fastest gait that did not fall (the first
/// of `tuned_order` on a tie).
std::string reachSentence(const Study& study, const std::vector<LibraryRow>& by_speed,
                          const std::vector<LibraryRow>& tuned_order) {
  double reach = NAN, fastest = -INFINITY, fastest_at = NAN, fastest_rms = NAN;
  for (const LibraryRow& r : by_speed) {
    if (!r.has_run || r.fell) break;
    reach = r.speed;
  }
  for (const LibraryRow& r : tuned_order) {
    if (!r.has_run || r.fell) continue;
    if (r.mean_speed > fastest) {
      fastest = r.mean_speed;
      fastest_at = r.speed;
      fastest_rms = r.speed_rms;
    }
  }
  std::ostringstream md;
  md << "\n**Reach:** every desired speed up to " << tableNumber(reach, "%.2f") << " m/s hops for "
     << tableNumber(study.acceptance.duration, "%.0f")
     << " s without falling; the fastest achieved mean speed of a gait that did not fall is "
     << tableNumber(fastest, "%.2f") << " m/s (at ẋ_d = " << tableNumber(fastest_at, "%.2f")
     << " m/s, per-hop RMS error " << tableNumber(fastest_rms, "%.2f") << " m/s).\n";
  return md.str();
}

/// The radius of a row and its interval's ends, NaN without a cycle.
double rowRadius(const LibraryRow& r) { return std::isfinite(r.radius) ? r.radius : NAN; }
double rowLower(const LibraryRow& r) { return std::isfinite(r.radius) ? r.lower : NAN; }
double rowUpper(const LibraryRow& r) { return std::isfinite(r.radius) ? r.upper : NAN; }

}  // namespace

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

std::string convergenceData(const std::vector<EvaluationRecord>& history) {
  std::ostringstream dat;
  dat.precision(10);
  double best = INFINITY;
  for (size_t i = 0; i < history.size(); ++i) {
    best = std::min(best, history[i].penalized);
    dat << i + 1 << " " << history[i].penalized << " " << best << " "
        << (history[i].failed ? 1 : 0) << "\n";
  }
  return dat.str();
}

common::Figure convergenceFigure(const std::vector<EvaluationRecord>& history,
                                 const std::string& title) {
  std::vector<double> costs;
  for (const auto& r : history) costs.push_back(r.penalized);
  common::Figure fig;
  fig.stem = "convergence";
  fig.data = convergenceData(history);
  fig.body = "set encoding utf8\nset termoption noenhanced\nset title " +
             common::gnuplotQuoted(title) + "\nset grid\n" +
             (common::spansDecades(costs, 1.0) ? "set logscale y\n" : "") +
             "set xlabel 'evaluation'\nset ylabel 'cost, penalized (1)'\n"
             "set key outside right top vertical Left reverse\n"
             "plot 'convergence.dat' u 1:($4==0?$2:1/0) w p pt 7 ps 0.6 lc rgb '#7f7f7f' "
             "t 'candidate', '' u 1:($4==1?$2:1/0) w p pt 2 ps 0.8 lc rgb '#d62728' t 'failed (fell)', "
             "'' u 1:3 w steps lw 2 lc rgb '#1f77b4' t 'best so far'\n";
  fig.width = 900;
  fig.height = 480;
  return fig;
}

json searchSummary(const Study& study, double speed, const SpeedSearch& search,
                   const controller::FsmParams& best_params) {
  const EvaluationRecord& best = search.history[search.best];
  json summary;
  summary["study"] = study.name;
  summary["speed"] = speed;
  summary["algorithm"] = study.algorithm.name;
  summary["seed"] = study.algorithm.seed;
  summary["evaluations"] = static_cast<int>(search.history.size());
  summary["failed_evaluations"] = search.failed;
  summary["stop_reason"] = search.stop_reason;
  summary["best"] = {{"eval", search.best + 1},
                     {"cost", best.cost},
                     {"penalized", best.penalized},
                     {"feasible", feasible(best)},
                     {"violations", json::object()},
                     {"values", json::object()}};
  // What makes the best set infeasible: each violated constraint by how
  // much (g > 0, in the constraint's unit), and a failure's reason.
  for (size_t i = 0; i < best.constraints.size() && i < search.constraint_names.size(); ++i)
    if (best.constraints[i] > 0)
      summary["best"]["violations"][search.constraint_names[i]] = best.constraints[i];
  if (best.failed) summary["best"]["failure"] = best.reason;
  const std::vector<double> best_values = tunedValues(study, best_params);
  for (size_t i = 0; i < study.parameters.size(); ++i)
    summary["best"]["values"][study.parameters[i].key] = best_values[i];
  summary["best_params"] = json::object();
  for (const auto& f : controller::kFsmParamFields)
    summary["best_params"][f.key] = best_params.*(f.member);
  summary["start"] = {{"cost", search.start.cost},
                      {"penalized", search.start.penalized},
                      {"failed", search.start.failed},
                      {"reason", search.start.reason}};
  return summary;
}

void addAcceptanceSummary(const Study& study, const AcceptanceResult& a, json& summary) {
  summary["acceptance_run"] = runMetrics(a.best_run, study.window);
  summary["start_run"] = runMetrics(a.start_run, study.window);
  if (!a.stability) return;
  if (a.first_cloud.pairs > 0)
    summary["spectral_radius_first_cloud"] = {{"pairs", a.first_cloud.pairs},
                                              {"spectral_radius", a.first_cloud.radius},
                                              {"lower", a.first_cloud.lower},
                                              {"upper", a.first_cloud.upper}};
  summary["stability_method"] = toString(study.stability.method);
  if (study.stability.method == StabilityMethod::kRegression) {
    summary["spectral_radius_lower"] = common::jsonNumber(a.best.lower);
    summary["spectral_radius_upper"] = common::jsonNumber(a.best.upper);
    summary["spectral_radius_confidence"] = study.stability.regression.confidence;
  }
  summary["spectral_radius"] = common::jsonNumber(a.best.radius);
  summary["spectral_radius_note"] = a.best.note;
  summary["start_spectral_radius"] = common::jsonNumber(a.start.radius);
  summary["start_spectral_radius_note"] = a.start.note;
}

namespace {

/// The unit of a constraint's g (ConstraintSpec): how much of the bound's
/// own unit one unit of g is, and that unit.
std::pair<double, const char*> constraintScale(const std::string& name) {
  if (name == "current_max") return {1e-3, "A"};
  if (name == "speed_rms_max") return {0.1, "m/s"};
  if (name == "spectral_radius_max") return {0.1, ""};
  return {0.1, "rad"};  // pitch_max, pitch_min, leg_angle_max
}

}  // namespace

json violationsFromHistory(const std::string& history_csv, int eval) {
  json out = json::object();
  std::istringstream in(history_csv);
  std::string header, line;
  if (!std::getline(in, header)) return out;
  auto split = [](const std::string& s) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ss(s);
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    return cells;
  };
  const std::vector<std::string> names = split(header);
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    if (cells.empty() || cells[0] != std::to_string(eval)) continue;
    for (size_t i = 0; i < names.size() && i < cells.size(); ++i) {
      if (names[i].rfind("g_", 0) != 0 || cells[i].empty()) continue;
      char* end = nullptr;
      const double g = std::strtod(cells[i].c_str(), &end);
      if (end && *end == '\0' && g > 0) out[names[i].substr(2)] = g;
    }
    break;
  }
  return out;
}

std::string infeasibleNote(const json& summary) {
  if (!summary.contains("best") || !summary["best"].is_object()) return "";
  const json& best = summary["best"];
  if (!best.contains("feasible") || !best["feasible"].is_boolean() || best["feasible"].get<bool>())
    return "";
  std::string what;
  if (best.contains("violations") && best["violations"].is_object())
    for (const auto& [name, g] : best["violations"].items())
      if (g.is_number()) {
        const auto [scale, unit] = constraintScale(name);
        what += (what.empty() ? "" : ", ") + name + " exceeded by " +
                tableNumber(g.get<double>() * scale, "%.3g") + (*unit ? " " : "") + unit;
      }
  if (best.contains("failure") && best["failure"].is_string())
    what += (what.empty() ? "" : ", ") + std::string("failed: ") + best["failure"].get<std::string>();
  if (what.empty()) what = "a constraint is violated (history.csv's g_ columns say which)";
  return "the best set is infeasible: " + what +
         "; its penalized cost is the one the search ranked by";
}

std::string comparisonMarkdown(const Study& study, const controller::FsmParams& start,
                               const SpeedOutcome& search, const AcceptanceResult& acceptance) {
  std::ostringstream md;
  md << "# " << study.name << " at ẋ_d = " << tableNumber(search.speed, "%.2f")
     << " m/s: start set against the tuned set\n\n";
  if (const std::string note = infeasibleNote(search.summary); !note.empty())
    md << "> **Warning: " << note << ".**\n\n";
  md
     << "Start set `" << study.start_file << "`; tuned set `best_params.yaml` (evaluation "
     << search.summary.at("best").at("eval").get<int>() << " of " << search.evaluations << ", "
     << study.algorithm.name << ", seed " << study.algorithm.seed << "). Runs of "
     << tableNumber(study.acceptance.duration, "%.0f")
     << " s on the nominal model from the study's initial condition; metrics over the last "
     << study.window << " hops.\n\n"
     << comparisonTable(study, search.summary, acceptance);
  if (const std::string beat = beatStartSentence(
          study, beatStartRows(study, acceptance.start_run, acceptance.best_run));
      !beat.empty())
    md << "\n" << beat << "\n";
  md << "\n## Tuned values\n\n"
     << tunedValuesTable(study, start, search.best_values)
     << "\n![convergence](convergence.png)\n";
  if (acceptance.stability)
    md << "\nStability report: [stability/stability.md](stability/stability.md)\n";
  return md.str();
}

std::string libraryMarkdown(const Study& study, const std::vector<SpeedOutcome>& speeds) {
  const std::vector<LibraryRow> tuned_order = libraryRows(speeds);
  const std::vector<LibraryRow> by_speed = bySpeed(tuned_order);
  std::string md = libraryHeader(study);
  for (const LibraryRow& r : by_speed) md += libraryTableRow(r);
  std::string shortfalls;
  if (!study.acceptance.shortfall.empty()) {
    shortfalls = "\n## Stated shortfalls\n\nCriteria of `acceptance` these speeds do not meet, "
                 "and what limits them (`hoptune check` shows their rows as warnings):\n\n"
                 "| ẋ_d [m/s] | criteria not met | what limits it |\n|---|---|---|\n";
    std::vector<AcceptanceSpec::Shortfall> sorted = study.acceptance.shortfall;
    std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.speed < b.speed; });
    for (const auto& sf : sorted) {
      std::string criteria;
      for (const auto& c : sf.criteria) criteria += (criteria.empty() ? "" : ", ") + c;
      shortfalls += "| " + tableNumber(sf.speed, "%.2f") + " | " + criteria + " | " + sf.reason + " |\n";
    }
  }
  return md + secondCloudNote(study, by_speed) + reachSentence(study, by_speed, tuned_order) +
         shortfalls + libraryBasinSection(study, speeds) + "\n![library](library.png)\n\n![tuned parameters against speed](library_gains.png)\n";
}

std::string libraryData(const std::vector<SpeedOutcome>& speeds) {
  std::ostringstream dat;
  for (const LibraryRow& r : bySpeed(libraryRows(speeds)))
    dat << r.speed << " " << r.mean_speed << " " << r.speed_rms << " " << (r.fell ? 1 : 0) << " "
        << rowRadius(r) << " " << rowLower(r) << " " << rowUpper(r) << "\n";
  return dat.str();
}

common::Figure libraryFigure(const Study& study, const std::vector<SpeedOutcome>& speeds) {
  bool any_interval = false;
  std::vector<double> radii;
  double top = 1.2;
  for (const LibraryRow& r : libraryRows(speeds)) {
    any_interval = any_interval || std::isfinite(rowUpper(r));
    if (!std::isfinite(rowRadius(r))) continue;
    radii.push_back(rowRadius(r));
    top = std::max({top, 1.1 * rowRadius(r), std::isfinite(rowUpper(r)) ? 1.1 * rowUpper(r) : 0.0});
  }
  const bool any_radius = !radii.empty();
  // Panel 1: achieved against desired speed (the diagonal is perfect
  // tracking), the per-hop RMS error as bars, falls marked. Panel 2: the
  // spectral radius where a speed has a period-one cycle, its interval as
  // bars when it has one, against the line ρ = 1 inside the frame. Keys
  // go outside, clear of the points.
  const std::string d = "'library.dat'";
  std::string gp = "set encoding utf8\nset termoption noenhanced\n";
  if (any_radius) gp += "set multiplot layout 2,1\n";
  gp += "set grid\nset key outside right top vertical Left reverse\n"
        "set lmargin 10; set rmargin 46\n"
        "set xlabel 'desired speed ẋ_d (m/s)'\nset ylabel 'achieved mean speed (m/s)'\n"
        "set xrange [-0.1:*]\n"
        "plot x w l dt 2 lc rgb '#7f7f7f' t 'achieved = desired', " + d +
        " u 1:($4==0?$2:1/0):3 w yerrorbars pt 7 lc rgb '#1f77b4' "
        "t 'mean speed, bar = per-hop RMS error', " +
        d + " u 1:($4==1?$2:1/0) w p pt 2 ps 2 lc rgb '#d62728' t " +
        common::gnuplotQuoted("fell within " + common::formatExactG(study.acceptance.duration) +
                              " s") + "\n";
  if (any_radius) {
    gp += "set ylabel 'spectral radius ρ (1)'\n";
    gp += common::spansDecades(radii) ? "set logscale y\nset yrange [*:*]\n"
                                      : "set yrange [0:" + num(top) + "]\n";
    gp += "plot " + d + " u 1:5 w lp pt 5 lc rgb '#2ca02c' t 'spectral radius'";
    if (any_interval)
      gp += ", " + d + " u 1:5:6:7 w yerrorbars pt 5 lc rgb '#2ca02c' t 'its interval'";
    gp += ", 1 w l lw 1.5 dt 2 lc rgb 'black' t 'ρ = 1 (stability boundary)'\nunset multiplot\n";
  }
  common::Figure fig;
  fig.stem = "library";
  fig.data = libraryData(speeds);
  fig.body = gp;
  fig.width = 900;
  fig.height = any_radius ? 800 : 480;
  return fig;
}

std::string libraryGainsData(const Study& study, const std::vector<SpeedOutcome>& speeds) {
  std::vector<const SpeedOutcome*> order;
  for (const auto& s : speeds) order.push_back(&s);
  std::stable_sort(order.begin(), order.end(),
                   [](const SpeedOutcome* a, const SpeedOutcome* b) { return a->speed < b->speed; });
  std::ostringstream dat;
  dat.precision(10);
  dat << "# desired_speed";
  for (const auto& p : study.parameters) dat << " " << p.key;
  dat << "\n";
  for (const SpeedOutcome* s : order) {
    dat << s->speed;
    for (std::size_t i = 0; i < study.parameters.size(); ++i)
      dat << " " << (i < s->best_values.size() ? s->best_values[i] : NAN);
    dat << "\n";
  }
  return dat.str();
}

common::Figure libraryGainsFigure(const Study& study, const std::vector<SpeedOutcome>& speeds) {
  const int n = static_cast<int>(study.parameters.size());
  const int cols = n <= 3 ? 1 : 2;
  const int rows = (n + cols - 1) / cols;
  std::ostringstream gp;
  gp << "set encoding utf8\nset termoption noenhanced\n"
     << "set multiplot layout " << rows << "," << cols << " title "
     << common::gnuplotQuoted("Gait library " + study.name + ": tuned parameters against speed")
     << "\nset grid\nset key outside below horizontal\nset xlabel 'desired speed ẋ_d (m/s)'\n"
     << "set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\n";
  for (int i = 0; i < n; ++i) {
    const TunedParameter& p = study.parameters[static_cast<std::size_t>(i)];
    const controller::FsmParamField* field = controller::findFsmParamField(p.key);
    const std::string unit = field != nullptr && std::string(field->unit) != "-"
                                 ? std::string(" (") + field->unit + ")"
                                 : std::string();
    gp << "set ylabel " << common::gnuplotQuoted(p.key + unit) << "\n"
       << (p.log_scale ? "set logscale y\n" : "unset logscale y\n")
       << "plot 'library_gains.dat' u 1:" << i + 2 << " w lp pt 7 lw 2 lc rgb '#1f77b4' t "
       << common::gnuplotQuoted(p.key) << ", " << num(p.lower) << " w l dt 2 lc rgb '#7f7f7f' t "
       << "'search bounds', " << num(p.upper) << " w l dt 2 lc rgb '#7f7f7f' notitle\n";
  }
  gp << "unset multiplot\n";
  common::Figure fig;
  fig.stem = "library_gains";
  fig.data = libraryGainsData(study, speeds);
  fig.body = n > 0 ? gp.str() : "";
  fig.width = cols == 1 ? 800 : 1200;
  fig.height = 120 + 300 * rows;
  return fig;
}

}  // namespace hoptune::optimize
