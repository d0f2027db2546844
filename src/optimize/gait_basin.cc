#include "optimize/gait_basin.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/text.h"
#include "optimize/kenken_return_map.h"
#include "sim/controller_state_json.h"
#include "sim/kenken_model.h"
#include "sim/stride_map.h"

namespace hoptune::optimize {
namespace {

bool isSectionState(const std::string& name) {
  const auto& names = sim::KenkenStrideMap::names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string readBack(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read back");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A section point as a state file that `hoptune simulate --initial` reads
/// (the plant state, the controller's memory and its clock phase).
void saveSectionState(const sim::ModelParams& model, const controller::FsmParams& params,
                      double accuracy, sim::SectionPoint p, const ::Eigen::VectorXd& x,
                      const std::string& path) {
  const sim::KenkenStrideMap map(model, params, accuracy);
  sim::KenkenModel km(model);
  p.x = fromEigen(x);
  SimTK::State s;
  controller::FsmState fsm;
  map.unpack(km, p, s, fsm);
  const sim::ControllerSnapshot snapshot{fsm, 0.0};
  sim::saveStateJson(km, s, path, &snapshot);
}

std::string percent(double f) { return common::tableNumber(100 * f, "%.0f"); }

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

poincare::AttractorBasin runGaitBasin(const sim::ModelParams& model, controller::FsmParams params,
                                      double speed, double accuracy, const GaitStability& g,
                                      const poincare::AttractorBasinOptions& options,
                                      const poincare::PoolMonitor& monitor) {
  params.xdot_d = speed;
  auto map = std::make_shared<const sim::KenkenStrideMap>(model, params, accuracy);
  const double phase = g.start.clock_phase;
  poincare::MapPool pool([map, phase] { return std::make_unique<KenkenReturnMap>(map, phase); });
  pool.setMonitor(monitor);
  poincare::AttractorBasin b = poincare::estimateAttractorBasin(pool, g.report.fixed_point.x, options);
  if (pool.stopped()) b.stopped = true;
  return b;
}

std::string writeGaitBasin(const poincare::AttractorBasin& b, const sim::ModelParams& model,
                           controller::FsmParams params, double speed, double accuracy,
                           const GaitStability& g, const std::vector<std::string>& plot_axes,
                           const std::string& replay_params, const std::string& dir) {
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
  nlohmann::json j = nlohmann::json::parse(readBack(dir + "/stability.json"));
  j["basin_monte_carlo"] = poincare::toJson(b, "xd");
  common::writeFileAtomic(dir + "/stability.json", j.dump(2) + "\n");
  common::writeFileAtomic(dir + "/stability.md",
                          readBack(dir + "/stability.md") +
                              poincare::attractorBasinMarkdown(
                                  b, "xd", plot_error.empty() ? "basin_mc.png" : "", replay));
  return plot_error;
}

std::string gaitBasinSummary(const poincare::AttractorBasin& b) {
  std::ostringstream out;
  const std::vector<poincare::OutcomeClass> classes = poincare::outcomeClasses(b, "xd");
  out << b.options.starts << " starts:";
  for (const auto& c : classes)
    out << " " << c.name << " " << c.share.successes << " (" << percent(c.share.fraction) << " %, ["
        << percent(c.share.lower) << ", " << percent(c.share.upper) << "] %)"
        << (&c == &classes.back() ? "" : ";");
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
