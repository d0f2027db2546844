#include "optimize/gait_basin.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/json_number.h"
#include "common/text.h"
#include "common/yaml_reader.h"
#include "optimize/kenken_return_map.h"
#include "sim/stride_map.h"

namespace hoptune::optimize {
namespace {

bool isSectionState(const std::string& name) {
  const auto& names = sim::KenkenStrideMap::names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string percent(double f) { return common::tableNumber(100 * f, "%.0f"); }

/// How the returned tolerance was set, for stability.md ("" without an envelope).
std::string envelopeNote(const GaitBasin& run) {
  if (!(run.envelope_margin > 0)) return "";
  std::ostringstream md;
  md << "\nReturned tolerance: the gait's own excursion over " << kEnvelopeStrides
     << " unperturbed strides from the section point is ";
  if (!run.envelope_failure.empty())
    md << "unknown (" << run.envelope_failure << "), so the requested "
       << common::tableNumber(run.requested_tolerance, "%g") << " was used.\n";
  else
    md << common::tableNumber(run.envelope, "%.3g") << " of the scales; a start counts as returned "
       << "within max(" << common::tableNumber(run.requested_tolerance, "%g") << ", "
       << common::tableNumber(run.envelope_margin, "%g") << " × that) = "
       << common::tableNumber(run.basin.options.return_tolerance, "%.3g")
       << ", i.e. back within the gait's own stride-to-stride variation.\n";
  return md.str();
}

}  // namespace

const std::vector<std::string>& kenkenBasinDistanceStates() {
  static const std::vector<std::string> states = {"phi", "z",  "q1",  "q2",  "q3", "phid",
                                                  "xd",  "zd", "q1d", "q2d", "q3d"};
  return states;
}

void checkKenkenBasinOptions(const poincare::AttractorBasinOptions& o,
                             const std::vector<std::string>& plot_axes, const std::string& what) {
  if (o.spread.empty()) throw std::invalid_argument(what + ": the spread names no state");
  for (const auto& s : o.spread)
    if (!isSectionState(s.state))
      throw std::invalid_argument(what + ": spread state '" + s.state +
                                  "' is not a section state of the stride map");
  for (const auto& axis : plot_axes)
    if (std::none_of(o.spread.begin(), o.spread.end(),
                     [&](const poincare::StartSpread& s) { return s.state == axis; }))
      throw std::invalid_argument(what + ": plot axis '" + axis + "' is not a spread state");
  for (const auto& d : o.distance_states)
    if (!isSectionState(d))
      throw std::invalid_argument(what + ": distance state '" + d + "' is not a section state");
  if (o.strides < 2 * o.period_max)
    throw std::invalid_argument(
        what + ": " + std::to_string(o.strides) + " strides confirm periods up to " +
        std::to_string(o.strides / 2) + " only (a period k is confirmed over the last 2k "
        "strides): give at least " + std::to_string(2 * o.period_max) +
        " strides or a smaller period_max");
}

GaitBasin runGaitBasin(const sim::ModelParams& model, controller::FsmParams params, double speed,
                       double accuracy, const GaitStability& g,
                       const poincare::AttractorBasinOptions& options, double envelope_margin,
                       const poincare::PoolMonitor& monitor) {
  params.xdot_d = speed;
  auto map = std::make_shared<const sim::KenkenStrideMap>(model, params, accuracy);
  const double phase = g.start.clock_phase;
  poincare::MapPool pool([map, phase] { return std::make_unique<KenkenReturnMap>(map, phase); });
  pool.setMonitor(monitor);
  GaitBasin out;
  out.requested_tolerance = options.return_tolerance;
  out.envelope_margin = envelope_margin;
  poincare::AttractorBasinOptions o = options;
  const ::Eigen::VectorXd& x_star = g.report.fixed_point.x;
  if (envelope_margin > 0) {
    std::vector<int> index;
    for (const auto& name : o.distance_states.empty() ? pool.names() : o.distance_states)
      index.push_back(pool.indexOf(name));
    pool.setPhase("gait envelope");
    ::Eigen::VectorXd x = x_star;
    double largest = 0;
    for (int k = 0; k < kEnvelopeStrides; ++k) {
      const poincare::MapResult r = pool.apply(x);
      if (!r.ok) {
        out.envelope_failure = "stride " + std::to_string(k + 1) + ": " + r.failure;
        break;
      }
      x = r.next;
      for (int i : index) largest = std::max(largest, std::abs(x[i] - x_star[i]) / pool.scales()[i]);
    }
    if (out.envelope_failure.empty()) {
      out.envelope = largest;
      o.return_tolerance = std::max(o.return_tolerance, envelope_margin * largest);
    }
  }
  out.basin = poincare::estimateAttractorBasin(pool, x_star, o);
  if (pool.stopped()) out.basin.stopped = true;
  return out;
}

std::string writeGaitBasin(const GaitBasin& run, const sim::ModelParams& model,
                           controller::FsmParams params, double speed, double accuracy,
                           const GaitStability& g, const std::vector<std::string>& plot_axes,
                           const std::string& replay_params, const std::string& dir) {
  const poincare::AttractorBasin& b = run.basin;
  namespace fs = std::filesystem;
  params.xdot_d = speed;
  for (const auto& e : fs::directory_iterator(dir)) {  // an earlier run's replay files
    const std::string f = e.path().filename().string();
    if (f.rfind("basin_start_", 0) == 0 && e.path().extension() == ".json") fs::remove(e.path());
  }
  const std::vector<poincare::OutcomeClass> classes = poincare::outcomeClasses(b, "xd");
  for (const auto& c : classes)
    saveSectionState(model, params, accuracy, g.start,
                     b.starts[static_cast<std::size_t>(c.representative)].x0,
                     dir + "/basin_start_" + c.name + ".json");
  common::writeFileAtomic(dir + "/basin_mc.csv", poincare::attractorBasinCsv(b, "xd"));
  const std::string x = plot_axes.empty() ? b.options.spread.front().state : plot_axes.front();
  const std::string y = plot_axes.size() > 1 ? plot_axes[1] : "";
  const std::string plot_error = poincare::writeAttractorBasinPlot(
      b, x, y, dir, "basin_mc",
      "Basin, " + std::to_string(b.options.starts) + " random starts: outcome after up to " +
          std::to_string(b.options.strides) + " strides",
      "xd");
  // Replay: K strides of the gait's period and one more second.
  char duration[32];
  std::snprintf(duration, sizeof duration, "%.0f",
                std::ceil((b.options.strides + 1) * g.report.fixed_point.period + 1));
  const auto replay = [&](const poincare::OutcomeClass& c) {
    return "`hoptune simulate --controller fsm --params " + replay_params + " --speed " +
           common::tableNumber(speed, "%g") + " --duration " + duration +
           " --initial basin_start_" + c.name + ".json`";
  };
  nlohmann::json j = nlohmann::json::parse(common::readInputFile(dir + "/stability.json"));
  j["basin_monte_carlo"] = poincare::toJson(b, "xd");
  if (run.envelope_margin > 0)
    j["basin_monte_carlo"]["gait_envelope"] = {
        {"strides", kEnvelopeStrides},
        {"excursion", common::jsonNumber(run.envelope)},
        {"margin", common::jsonNumber(run.envelope_margin)},
        {"requested_return_tolerance", common::jsonNumber(run.requested_tolerance)},
        {"failure", run.envelope_failure}};
  common::writeFileAtomic(dir + "/stability.json", j.dump(2) + "\n");
  common::writeFileAtomic(dir + "/stability.md",
                          common::readInputFile(dir + "/stability.md") +
                              poincare::attractorBasinMarkdown(
                                  b, "xd", plot_error.empty() ? "basin_mc.png" : "", replay) +
                              envelopeNote(run));
  return plot_error;
}

std::string gaitBasinSummary(const GaitBasin& run) {
  const poincare::AttractorBasin& b = run.basin;
  std::ostringstream out;
  const std::vector<poincare::OutcomeClass> classes = poincare::outcomeClasses(b, "xd");
  out << b.options.starts << " starts:";
  for (const auto& c : classes)
    out << " " << c.name << " " << c.share.successes << " (" << percent(c.share.fraction) << " %, ["
        << percent(c.share.lower) << ", " << percent(c.share.upper) << "] %)"
        << (&c == &classes.back() ? "" : ";");
  if (run.envelope_margin > 0 && std::isfinite(run.envelope))
    out << " (returned within " << common::tableNumber(b.options.return_tolerance, "%.3g")
        << ": " << common::tableNumber(run.envelope_margin, "%g") << " x the gait's own excursion "
        << common::tableNumber(run.envelope, "%.3g") << ")";
  out << "\n";
  const auto xd = std::find(b.names.begin(), b.names.end(), "xd") - b.names.begin();
  for (const auto& o : b.orbits) {
    char line[160];
    std::snprintf(line, sizeof line, "period-%d orbit: mean xd %.3f m/s, xd %.3f to %.3f m/s, %d starts\n",
                  o.period, o.mean[xd], o.min[xd], o.max[xd], o.share.successes);
    out << line;
  }
  return out.str();
}

}  // namespace hoptune::optimize
