#include "optimize/study.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <sstream>

#include "optimize/gait_basin.h"
#include "optimize/search/search.h"
#include "optimize/study_runner.h"
#include "sim/stride_map.h"
#include "common/exact_number.h"
#include "common/text.h"
#include "common/yaml_reader.h"

namespace hoptune::optimize {
namespace {

constexpr double kInf = common::kNoBound;

// Study-file text of a number: the ±1e300 that stand for "no bound" as inf.
std::string num(double v) { return common::boundText(v); }

using common::YamlMap;

/// The text of a list entry in messages.
std::string scalarText(const YAML::Node& n) {
  return n.IsScalar() ? n.Scalar() : std::string("<not a scalar>");
}

/// Entry `i` of the list `list` under the key path `list_key` of `r`'s
/// file, as a plain number; refused with `hint` (the valid values) when it
/// is not one.
double element(const YamlMap& r, const YAML::Node& list, size_t i, const std::string& list_key,
               const std::string& hint) {
  double v = 0;
  if (!common::plainNumber(list[i], v))
    r.fail(list_key + "[" + std::to_string(i) + "]",
           "= '" + scalarText(list[i]) + "' is not a number (" + hint + ")");
  return v;
}

void readEnsemble(YamlMap& parent, const std::string& key, EnsembleSpec& e) {
  if (!parent.has(key)) return;
  YamlMap r = parent.map(key);
  e.members = r.integer("members", e.members, 0, 64);
  e.seed = static_cast<std::uint64_t>(r.number("seed", static_cast<double>(e.seed), 0, 4294967295.0));
  e.include_nominal = r.flag("include_nominal", e.include_nominal);
  e.reduce = r.choice("reduce", "mean", {"mean", "worst"}) == "worst" ? EnsembleSpec::Reduce::kWorst
                                                                      : EnsembleSpec::Reduce::kMean;
  e.drop_height = r.number("drop_height", e.drop_height, 0, 0.1);
  e.forward_speed = r.number("forward_speed", e.forward_speed, 0, 1.0);
  if (r.has("relative")) {
    YamlMap rr = r.map("relative");
    const std::vector<std::string> names = sim::modelFieldNames();
    for (const std::string& field : rr.keys()) {
      bool ok = false;
      for (const auto& n : names) ok = ok || n == field;
      if (!ok)
        rr.fail(rr.full(field), "is not a model field (see studies/models/kenken.yaml; e.g. "
                                "body.mass, leg.spring_stiffness, hydraulics.bulk_modulus)");
      e.relative[field] = rr.number(field, 0, 0, 0.5);
    }
    rr.finish();
  }
  r.finish();
}

/// The study's name ([a-z0-9_-]+) and description.
void readName(YamlMap& top, Study& s) {
  s.name = top.text("name", "", true);
  for (char c : s.name)
    if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) ||
          c == '_' || c == '-'))
      top.fail("name", "= '" + s.name + "' may only hold a-z, 0-9, '_' and '-'");
  if (s.name.empty()) top.fail("name", "must not be empty");
  s.description = top.text("description", "");
}

/// The model and start files, which must load (their paths resolved by
/// `resolve`). Returns the start set: every untuned key, and the default
/// initial values.
controller::FsmParams readDataFiles(YamlMap& top, Study& s,
                                    const std::function<std::string(const std::string&)>& resolve) {
  s.model_file = top.text("model", s.model_file);
  s.start_file = top.text("start", s.start_file);
  auto path = [&](const std::string& p) { return resolve ? resolve(p) : p; };
  controller::FsmParams start;
  try {
    start = controller::readFsmParams(path(s.start_file));
  } catch (const std::exception& e) {
    top.fail("start", "= '" + s.start_file + "' cannot be used: " + e.what());
  }
  try {
    sim::loadModelParams(path(s.model_file));
  } catch (const std::exception& e) {
    top.fail("model", "= '" + s.model_file + "' cannot be used: " + e.what());
  }
  return start;
}

/// The FSM field of a tuned key of `parameters`: refused unless tunable
/// (not a 0/1 switch, not xdot_d, which scenario.speeds sets).
const controller::FsmParamField& tunableField(const YamlMap& parameters, const std::string& key) {
  const controller::FsmParamField* f = controller::findFsmParamField(key);
  if (!f || controller::isSwitch(*f) || key == "xdot_d") {
    std::string list;
    for (const auto& g : controller::kFsmParamFields)
      if (!controller::isSwitch(g) && std::string(g.key) != "xdot_d")
        list += (list.empty() ? "" : ", ") + std::string(g.key);
    parameters.fail(parameters.full(key), "is not a tunable FSM parameter (valid: " + list + ")");
  }
  return *f;
}

/// One tuned parameter `key` (field `f`) from its map `r`; its initial
/// value defaults to `start_value` clamped to the bounds.
TunedParameter readTunedParameter(YamlMap& r, const std::string& key,
                                  const controller::FsmParamField& f, double start_value) {
  TunedParameter t;
  t.key = key;
  t.lower = r.number("lower", 0, f.min, f.max, true);
  t.upper = r.number("upper", 0, f.min, f.max, true);
  if (!(t.upper > t.lower))
    r.fail(r.full("upper"), "= " + num(t.upper) + " must exceed lower = " + num(t.lower));
  t.initial = r.number("initial", std::min(std::max(start_value, t.lower), t.upper), t.lower,
                       t.upper);
  t.log_scale = r.choice("scale", "linear", {"linear", "log"}) == "log";
  if (t.log_scale && t.lower <= 0)
    r.fail(r.full("lower"), "= " + num(t.lower) + " must be > 0 for scale: log");
  r.finish();
  return t;
}

/// `parameters`: the tuned keys, in the file's order.
void readParameters(YamlMap& top, const controller::FsmParams& start,
                    std::vector<TunedParameter>& tuned) {
  const YAML::Node params = top.child("parameters");
  if (!params || !params.IsMap() || params.size() == 0)
    top.fail("parameters", "must be a non-empty map of FSM parameter keys (e.g. k_p, phi_d, "
                           "i_c, k_f, theta_b) to {lower, upper, initial, scale}");
  YamlMap pr = top.map("parameters");
  for (const std::string& key : pr.keys()) {
    const controller::FsmParamField& f = tunableField(pr, key);
    YamlMap r = pr.map(key);
    tuned.push_back(readTunedParameter(r, key, f, start.*(f.member)));
  }
  pr.finish();
}

/// `scenario`: the desired speeds, the duration and window, and the
/// initial condition.
void readScenario(YamlMap& top, Study& s) {
  YamlMap r = top.map("scenario");
  if (r.has("speeds")) {
    const YAML::Node sp = r.child("speeds");
    if (!sp.IsSequence() || sp.size() == 0)
      r.fail("scenario.speeds", "must be a non-empty list of desired speeds in [-3, 3] m/s");
    s.speeds.clear();
    for (size_t i = 0; i < sp.size(); ++i) {
      const double v = element(r, sp, i, "scenario.speeds", "valid range [-3, 3] m/s");
      if (!(v >= -3 && v <= 3))
        r.fail("scenario.speeds[" + std::to_string(i) + "]",
               "= " + num(v) + " is outside the valid range [-3, 3] m/s");
      s.speeds.push_back(v);
    }
  }
  s.warm_start = r.flag("warm_start", s.warm_start);
  s.start_library = r.text("start_library", s.start_library);
  s.duration = r.number("duration", s.duration, 1, 120);
  s.window = r.integer("window", s.window, 2, 100);
  if (r.has("initial")) {
    YamlMap ir = r.map("initial");
    s.initial.drop_height = ir.number("drop_height", s.initial.drop_height, 0, 1);
    s.initial.leg_length = ir.number("leg_length", s.initial.leg_length, 0.31, 0.52);
    s.initial.forward_speed = ir.number("forward_speed", s.initial.forward_speed, -3, 3);
    ir.finish();
  }
  r.finish();
}

/// scenario.start_library: a set for every speed, each tuned value within
/// its bounds (read after the parameters and the speeds).
void checkStartLibrary(YamlMap& top, const Study& s,
                       const std::function<std::string(const std::string&)>& resolve) {
  if (s.start_library.empty()) return;
  YamlMap r = top.map("scenario");
  const std::string key = "scenario.start_library";
  for (double v : s.speeds) {
    const std::string path = s.start_library + "/" + speedDirName(v) + "/best_params.yaml";
    controller::FsmParams p;
    try {
      p = controller::readFsmParams(resolve ? resolve(path) : path);
    } catch (const std::exception& e) {
      r.fail(key, "= '" + s.start_library + "' has no usable set for " + num(v) + " m/s (" +
                      path + "): " + e.what());
    }
    for (const TunedParameter& t : s.parameters) {
      const double x = p.*(controller::findFsmParamField(t.key)->member);
      if (!(x >= t.lower && x <= t.upper))
        r.fail(key, "= '" + s.start_library + "': " + path + " has " + t.key + " = " + num(x) +
                        ", outside its bounds [" + num(t.lower) + ", " + num(t.upper) + "]");
    }
  }
}

/// `objective`: the weights of the terms and their targets.
void readObjective(YamlMap& top, ObjectiveSpec& o) {
  YamlMap r = top.map("objective");
  o.speed_error = r.number("speed_error", o.speed_error, 0, 1e6);
  o.period = r.number("period", o.period, 0, 1e6);
  o.period_target = r.number("period_target", o.period_target, 0.05, 5);
  o.apex_height = r.number("apex_height", o.apex_height, 0, 1e6);
  o.apex_target = r.number("apex_target", o.apex_target, 0.2, 2);
  o.pitch = r.number("pitch", o.pitch, 0, 1e6);
  o.hop_variation = r.number("hop_variation", o.hop_variation, 0, 1e6);
  o.cost_of_transport = r.number("cost_of_transport", o.cost_of_transport, 0, 1e6);
  o.energy_per_hop = r.number("energy_per_hop", o.energy_per_hop, 0, 1e6);
  o.stability = r.number("stability", o.stability, 0, 1e6);
  o.fall_penalty = r.number("fall_penalty", o.fall_penalty, 1, 1e9);
  r.finish();
}

/// stability.amplitude: one amplitude, or an ascending ladder
/// (GaitStabilityOptions::amplitudes).
void readAmplitude(YamlMap& r, StabilitySpec& st) {
  auto& g = st.regression;
  if (!(r.has("amplitude") && r.child("amplitude").IsSequence())) {
    g.amplitude = r.number("amplitude", g.amplitude, 1e-6, 10);
    return;
  }
  const YAML::Node list = r.child("amplitude");
  const std::string range = "an ascending list of numbers in [1e-06, 10]";
  if (list.size() == 0) r.fail("stability.amplitude", "must be a number or " + range);
  st.amplitudes.clear();
  for (size_t i = 0; i < list.size(); ++i) {
    const double v = element(r, list, i, "stability.amplitude", "valid: " + range);
    if (!(v >= 1e-6 && v <= 10) || (i > 0 && !(v > st.amplitudes.back())))
      r.fail("stability.amplitude[" + std::to_string(i) + "]",
             "= " + scalarText(list[i]) + " is out of place (valid: " + range + ")");
    st.amplitudes.push_back(v);
  }
  g.amplitude = st.amplitudes.front();
  if (st.amplitudes.size() == 1) st.amplitudes.clear();
}

/// stability.states: the section states the regression fits, each once.
void readStates(YamlMap& r, poincare::RegressionOptions& g) {
  if (!r.has("states")) return;
  const YAML::Node list = r.child("states");
  const auto& names = sim::KenkenStrideMap::names();
  std::string valid;
  for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
  if (!list.IsSequence() || list.size() == 0)
    r.fail("stability.states", "must be a non-empty list of section states (valid: " + valid + ")");
  g.states.clear();
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string v = scalarText(list[i]);
    if (std::find(names.begin(), names.end(), v) == names.end())
      r.fail("stability.states[" + std::to_string(i) + "]",
             "= '" + v + "' is not a section state (valid: " + valid + ")");
    if (std::find(g.states.begin(), g.states.end(), v) != g.states.end())
      r.fail("stability.states[" + std::to_string(i) + "]", "= '" + v + "' is given twice");
    g.states.push_back(v);
  }
}

/// `stability`: the map's integration and Newton settings, the method, and
/// the regression's.
void readStability(YamlMap& top, StabilitySpec& st) {
  YamlMap r = top.map("stability");
  st.accuracy = r.number("accuracy", st.accuracy, 1e-12, 1e-6);
  st.settle = r.integer("settle", st.settle, 1, 200);
  st.epsilon = r.number("epsilon", st.epsilon, 1e-8, 1e-2);
  st.newton = r.integer("newton", st.newton, 0, 20);
  st.no_cycle_radius = r.number("no_cycle_radius", st.no_cycle_radius, 1, 100);
  st.residual_max = r.number("residual_max", st.residual_max, 1e-12, 1);
  st.stop_without_cycle = r.flag("stop_without_cycle", st.stop_without_cycle);
  st.method = *parseStabilityMethod(r.choice("method", toString(st.method), {"newton", "regression"}));
  st.orbit = r.integer("orbit", st.orbit, 2, 200);
  auto& g = st.regression;
  readAmplitude(r, st);
  g.min_explained = r.number("min_explained", g.min_explained, 0, 0.999);
  g.pairs = r.integer("pairs", g.pairs, 0, 100000);
  st.pairs_undecided = r.integer("pairs_undecided", st.pairs_undecided, 0, 100000);
  if (st.pairs_undecided > 0 && g.pairs > 0 && st.pairs_undecided <= g.pairs)
    r.fail("stability.pairs_undecided", "= " + std::to_string(st.pairs_undecided) +
                                            " must be above stability.pairs = " +
                                            std::to_string(g.pairs) + " (or 0: off)");
  g.seed = static_cast<std::uint64_t>(r.integer("seed", static_cast<int>(g.seed), 0, 2147483647));
  g.lead = r.integer("lead", g.lead, 0, 20);
  g.strides = r.integer("strides", g.strides, 1, 20);
  g.horizon = r.integer("horizon", g.horizon, 1, 20);
  readStates(r, g);
  r.finish();
}

/// `basin`: the Monte-Carlo basin of the report phase.
void readBasin(YamlMap& top, BasinSpec& b) {
  if (!top.has("basin")) return;
  YamlMap r = top.map("basin");
  b.starts = r.integer("starts", b.starts, 0, 100000);
  b.seed = static_cast<std::uint64_t>(r.number("seed", static_cast<double>(b.seed), 0, 4294967295.0));
  if (r.has("spread")) {
    YamlMap rs = r.map("spread");
    b.spread.clear();
    for (const std::string& state : rs.keys())
      b.spread.push_back({state, rs.number(state, 0, 1e-12, 10, true)});
    rs.finish();
    if (b.spread.empty()) r.fail("basin.spread", "names no state (e.g. {z: 0.01, xd: 0.1})");
  }
  b.strides = r.integer("strides", b.strides, 2, 400);
  b.period_max = r.integer("period_max", b.period_max, 1, 50);
  b.return_tolerance = r.number("return_tolerance", b.return_tolerance, 1e-9, 1);
  b.recurrence = r.number("recurrence", b.recurrence, 1e-9, 1);
  b.envelope_margin = r.number("envelope_margin", b.envelope_margin, 0, 100);
  if (r.has("plot_axes")) {
    const YAML::Node list = r.child("plot_axes");
    if (!list.IsSequence() || list.size() == 0 || list.size() > 2)
      r.fail("basin.plot_axes", "must be a list of one or two spread states (e.g. [xd, z])");
    b.plot_axes.clear();
    for (size_t i = 0; i < list.size(); ++i) b.plot_axes.push_back(scalarText(list[i]));
  }
  if (r.has("states")) {
    const YAML::Node list = r.child("states");
    if (!list.IsSequence() || list.size() == 0)
      r.fail("basin.states", "must be a non-empty list of section states (e.g. [z, xd, phi, phid])");
    b.states.clear();
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string v = scalarText(list[i]);
      if (std::find(b.states.begin(), b.states.end(), v) != b.states.end())
        r.fail("basin.states[" + std::to_string(i) + "]", "= '" + v + "' is given twice");
      b.states.push_back(v);
    }
  }
  b.check_starts = r.integer("check_starts", b.check_starts, 0, b.starts);
  try {
    checkKenkenBasinOptions(b.options(b.starts), b.plot_axes, "basin");
  } catch (const std::invalid_argument& e) {
    std::string valid;
    for (const auto& n : sim::KenkenStrideMap::names()) valid += (valid.empty() ? "" : ", ") + n;
    r.fail("basin", e.what() + std::string(" (section states: ") + valid + ")");
  }
  r.finish();
}

/// `constraints`: the bounds on each scenario's result.
void readConstraints(YamlMap& top, ConstraintSpec& c) {
  YamlMap r = top.map("constraints");
  c.pitch_max = r.number("pitch_max", c.pitch_max, -1.5, kInf);
  c.pitch_min = r.number("pitch_min", c.pitch_min, -kInf, 1.5);
  c.leg_angle_max = r.number("leg_angle_max", c.leg_angle_max, 0, kInf);
  c.current_max = r.number("current_max", c.current_max, 0, kInf);
  c.speed_rms_max = r.number("speed_rms_max", c.speed_rms_max, 0, kInf);
  c.spectral_radius_max = r.number("spectral_radius_max", c.spectral_radius_max, 0, kInf);
  r.finish();
}

/// Refuses what SimTK's CMA-ES would: fewer than 2 tuned parameters, a
/// population of 1, or a budget below one generation.
void checkCmaes(const YamlMap& r, const AlgorithmSpec& a, int tuned) {
  if (tuned < 2)
    r.fail(r.full("name"), "= 'cmaes' needs at least 2 tuned parameters (SimTK CMAES); this "
                           "study tunes " + std::to_string(tuned));
  if (a.population == 1) r.fail(r.full("population"), "= 1: cmaes needs >= 2 (0 = default)");
  // SimTK CMAES's default population, 4 + floor(3 ln n).
  const int lambda =
      a.population > 0 ? a.population : 4 + static_cast<int>(std::floor(3 * std::log(tuned)));
  if (a.max_evaluations < lambda)
    r.fail(r.full("max_evaluations"), "= " + std::to_string(a.max_evaluations) +
                                          " is below the cmaes population " +
                                          std::to_string(lambda));
}

/// `algorithm`: the search, its budget and settings, for a study tuning
/// `tuned` parameters.
void readAlgorithm(YamlMap& top, int tuned, AlgorithmSpec& a) {
  YamlMap r = top.map("algorithm");
  std::vector<std::string> names;
  for (const auto& info : search::supportedAlgorithms()) names.push_back(info.name);
  a.name = r.choice("name", a.name, names);
  a.max_evaluations = r.integer("max_evaluations", a.max_evaluations, 1, 100000);
  a.seed = static_cast<std::uint64_t>(r.number("seed", static_cast<double>(a.seed), 0, 4294967295.0));
  a.initial_step = r.number("initial_step", a.initial_step, 1e-6, 1);
  a.population = r.integer("population", a.population, 0, 1000);
  a.x_tolerance = r.number("x_tolerance", a.x_tolerance, 0, 1);
  a.f_tolerance = r.number("f_tolerance", a.f_tolerance, 0, 1e6);
  a.penalty_weight = r.number("penalty_weight", a.penalty_weight, 0, 1e12);
  a.fd_step = r.number("fd_step", a.fd_step, 1e-6, 0.5);
  if (!(a.fd_step < 0.5)) r.fail(r.full("fd_step"), "= " + num(a.fd_step) + " must be < 0.5");
  if (a.name == "cmaes") checkCmaes(r, a, tuned);
  r.finish();
}

/// acceptance.spectral_radius_except: speeds of the study `s`.
void readRadiusExceptions(YamlMap& r, const Study& s, std::vector<double>& except) {
  if (!r.has("spectral_radius_except")) return;
  const YAML::Node ex = r.child("spectral_radius_except");
  if (!ex.IsSequence())
    r.fail("acceptance.spectral_radius_except", "must be a list of the study's speeds");
  for (size_t i = 0; i < ex.size(); ++i) {
    const double v = element(r, ex, i, "acceptance.spectral_radius_except",
                               "one of the study's speeds: " + studySpeedList(s));
    if (findStudySpeed(s, v) == nullptr)
      r.fail("acceptance.spectral_radius_except[" + std::to_string(i) + "]",
             "= " + num(v) + " is not one of the study's speeds (" + studySpeedList(s) + ")");
    except.push_back(v);
  }
}

/// acceptance.push_recovery: a list of maps, each the push's keys
/// (sim/disturbance.h; default the standard push) and the recovery's.
void readPushRecovery(YamlMap& r, std::vector<PushRecoverySpec>& out) {
  if (!r.has("push_recovery")) return;
  const YAML::Node list = r.child("push_recovery");
  const std::string key = r.full("push_recovery");
  if (!list.IsSequence())
    r.fail(key, "must be a list of maps (push keys t or phase, after, n, jx, jz, duration; "
                "recovery_hops, speed_tolerance, judged_hops); {} is the standard push");
  for (size_t i = 0; i < list.size(); ++i) {
    YamlMap m(list[i], r.source(), key + "[" + std::to_string(i) + "]");
    PushRecoverySpec p;
    p.recovery_hops = m.integer("recovery_hops", p.recovery_hops, 0, 100);
    p.speed_tolerance = m.number("speed_tolerance", p.speed_tolerance, 1e-6, 3);
    p.judged_hops = m.integer("judged_hops", p.judged_hops, 1, 100);
    p.push = sim::readPush(m, p.push);  // finishes the map
    out.push_back(p);
  }
}

/// acceptance.shortfall: a list of {speed, criteria, reason}, the speeds the
/// study's, each once.
void readShortfall(YamlMap& r, const Study& s, std::vector<AcceptanceSpec::Shortfall>& out) {
  if (!r.has("shortfall")) return;
  const YAML::Node list = r.child("shortfall");
  const std::string key = r.full("shortfall");
  const char* valid = "speed_error, push_recovery, basin, spectral_radius";
  if (!list.IsSequence())
    r.fail(key, "must be a list of {speed, criteria: [...], reason} (criteria: " + std::string(valid) + ")");
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string at = key + "[" + std::to_string(i) + "]";
    YamlMap m(list[i], r.source(), at);
    AcceptanceSpec::Shortfall sf;
    sf.speed = m.number("speed", 0, -3, 3, true);
    if (findStudySpeed(s, sf.speed) == nullptr)
      m.fail(m.full("speed"), "= " + num(sf.speed) + " is not one of the study's speeds (" + studySpeedList(s) + ")");
    for (const auto& other : out)
      if (std::abs(other.speed - sf.speed) <= 1e-9) m.fail(m.full("speed"), "= " + num(sf.speed) + " is given twice");
    const YAML::Node criteria = m.child("criteria");
    if (!criteria.IsSequence() || criteria.size() == 0)
      m.fail(m.full("criteria"), "must be a non-empty list of criteria (valid: " + std::string(valid) + ")");
    for (size_t k = 0; k < criteria.size(); ++k) {
      const std::string c = scalarText(criteria[k]);
      if (c != "speed_error" && c != "push_recovery" && c != "basin" && c != "spectral_radius")
        m.fail(m.full("criteria[" + std::to_string(k) + "]"), "= '" + c + "' is not a criterion (valid: " + valid + ")");
      sf.criteria.push_back(c);
    }
    sf.reason = m.text("reason", "", true);
    if (sf.reason.empty()) m.fail(m.full("reason"), "must say what limits the speed");
    m.finish();
    out.push_back(sf);
  }
}

/// `acceptance`: what `hoptune check` verifies, for the speeds of `s`.
void readAcceptance(YamlMap& top, Study& s) {
  YamlMap r = top.map("acceptance");
  auto& a = s.acceptance;
  a.duration = r.number("duration", a.duration, 1, 120);
  a.no_fall_up_to = r.number("no_fall_up_to", a.no_fall_up_to, -3, kInf);
  a.speed_error_max = r.number("speed_error_max", a.speed_error_max, 0, kInf);
  a.speed_rms_max = r.number("speed_rms_max", a.speed_rms_max, 0, kInf);
  a.pitch_max = r.number("pitch_max", a.pitch_max, -1.5, kInf);
  a.pitch_min = r.number("pitch_min", a.pitch_min, -kInf, 1.5);
  a.period_min = r.number("period_min", a.period_min, 0, 5);
  a.period_max = r.number("period_max", a.period_max, 0, kInf);
  a.spectral_radius_max = r.number("spectral_radius_max", a.spectral_radius_max, 0, kInf);
  readRadiusExceptions(r, s, a.spectral_radius_except);
  readPushRecovery(r, a.push_recovery);
  readShortfall(r, s, a.shortfall);
  if (r.has("beat_start")) {
    const YAML::Node list = r.child("beat_start");
    if (!list.IsSequence())
      r.fail("acceptance.beat_start", "must be a list of measures (valid: speed_rms, hop_variation, pitch)");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string m = scalarText(list[i]);
      const std::string key = "acceptance.beat_start[" + std::to_string(i) + "]";
      if (m != "speed_rms" && m != "hop_variation" && m != "pitch")
        r.fail(key, "= '" + m + "' is not a measure (valid: speed_rms, hop_variation, pitch)");
      if (std::find(a.beat_start.begin(), a.beat_start.end(), m) != a.beat_start.end())
        r.fail(key, "= '" + m + "' is given twice");
      a.beat_start.push_back(m);
    }
  }
  a.basin_returned_min = r.number("basin_returned_min", a.basin_returned_min, 0, 1);
  a.basin_check_returned_min = r.number("basin_check_returned_min", a.basin_check_returned_min, 0, 1);
  if ((a.basin_returned_min > 0 || a.basin_check_returned_min > 0) && s.basin.starts == 0)
    r.fail("acceptance.basin_returned_min", "needs a basin: set basin.starts above 0");
  a.reproduce_abs = r.number("reproduce_abs", a.reproduce_abs, 0, 1e3);
  a.reproduce_rel = r.number("reproduce_rel", a.reproduce_rel, 0, 1);
  readTransitionSpec(r, s.speeds, a.transition);
  r.finish();
}

}  // namespace

bool Study::evaluatorUsesStability() const {
  return objective.stability > 0 || constraints.spectral_radius_max < kInf;
}

int ConstraintSpec::count() const {
  int n = 0;
  n += pitch_max < kInf;
  n += pitch_min > -kInf;
  n += leg_angle_max < kInf;
  n += current_max < kInf;
  n += speed_rms_max < kInf;
  n += spectral_radius_max < kInf;
  return n;
}

namespace {

Study readStudy(YamlMap top, const std::string& origin,
                const std::function<std::string(const std::string&)>& resolve) {
  Study s;
  s.file = origin;
  readName(top, s);
  const controller::FsmParams start = readDataFiles(top, s, resolve);
  readParameters(top, start, s.parameters);
  readScenario(top, s);
  checkStartLibrary(top, s, resolve);
  readEnsemble(top, "ensemble", s.ensemble);
  readEnsemble(top, "held_out", s.held_out);
  readObjective(top, s.objective);
  readStability(top, s.stability);
  readBasin(top, s.basin);
  readConstraints(top, s.constraints);
  readAlgorithm(top, static_cast<int>(s.parameters.size()), s.algorithm);
  readAcceptance(top, s);
  s.disturbances = sim::readDisturbances(top, "disturbances");
  top.finish();
  return s;
}

}  // namespace

Study parseStudy(const std::string& yaml_text, const std::string& origin,
                 const std::function<std::string(const std::string&)>& resolve) {
  return common::rethrowAs<StudyError>([&] {
    return readStudy(YamlMap(common::parseYamlMap(yaml_text, origin), origin), origin, resolve);
  });
}

Study loadStudy(const std::string& path,
                const std::function<std::string(const std::string&)>& resolve) {
  return parseStudy(common::rethrowAs<StudyError>([&] { return common::readInputFile(path); }),
                    path, resolve);
}

namespace {

/// `values` as a flow list, "[a, b, c]".
template <class T, class Format>
std::string flowList(const std::vector<T>& values, Format format) {
  std::string list = "[";
  for (size_t i = 0; i < values.size(); ++i) list += (i ? ", " : "") + format(values[i]);
  return list + "]";
}

std::string numberList(const std::vector<double>& values) { return flowList(values, num); }

void writeScenario(std::ostream& os, const Study& s) {
  os << "scenario:\n  speeds: " << numberList(s.speeds) << "\n"
     << "  warm_start: " << (s.warm_start ? "true" : "false") << "\n"
     << (s.start_library.empty() ? "" : "  start_library: " + common::yamlQuoted(s.start_library) + "\n")
     << "  duration: " << num(s.duration) << "\n  window: " << s.window << "\n"
     << "  initial: {drop_height: " << num(s.initial.drop_height)
     << ", leg_length: " << num(s.initial.leg_length)
     << ", forward_speed: " << num(s.initial.forward_speed) << "}\n";
}

void writeEnsemble(std::ostream& os, const char* key, const EnsembleSpec& e) {
  os << key << ":\n"
     << "  members: " << e.members << "\n"
     << "  seed: " << e.seed << "\n"
     << "  include_nominal: " << (e.include_nominal ? "true" : "false") << "\n"
     << "  reduce: " << (e.reduce == EnsembleSpec::Reduce::kWorst ? "worst" : "mean") << "\n"
     << "  drop_height: " << num(e.drop_height) << "\n"
     << "  forward_speed: " << num(e.forward_speed) << "\n"
     << "  relative:" << (e.relative.empty() ? " {}" : "") << "\n";
  for (const auto& [k, v] : e.relative) os << "    " << k << ": " << num(v) << "\n";
}

void writeObjective(std::ostream& os, const ObjectiveSpec& o) {
  os << "objective:\n  speed_error: " << num(o.speed_error) << "\n  period: " << num(o.period)
     << "\n  period_target: " << num(o.period_target) << "\n  apex_height: "
     << num(o.apex_height) << "\n  apex_target: " << num(o.apex_target)
     << "\n  pitch: " << num(o.pitch) << "\n  hop_variation: " << num(o.hop_variation)
     << "\n  cost_of_transport: " << num(o.cost_of_transport)
     << "\n  energy_per_hop: " << num(o.energy_per_hop) << "\n  stability: " << num(o.stability)
     << "\n  fall_penalty: " << num(o.fall_penalty) << "\n";
}

void writeStability(std::ostream& os, const StabilitySpec& st) {
  os << "stability:\n  accuracy: " << num(st.accuracy) << "\n  settle: " << st.settle
     << "\n  epsilon: " << num(st.epsilon) << "\n  newton: " << st.newton
     << "\n  no_cycle_radius: " << num(st.no_cycle_radius)
     << "\n  residual_max: " << num(st.residual_max) << "\n";
  // Only when off (the default is on), so that older studies keep their hash.
  if (!st.stop_without_cycle) os << "  stop_without_cycle: false\n";
  // Written only when not the default, so that the checkpoint hash of a
  // Newton study is what it was before the regression method existed.
  if (st.method == StabilityMethod::kNewton) return;
  const auto& g = st.regression;
  os << "  method: " << toString(st.method) << "\n  orbit: " << st.orbit << "\n  amplitude: "
     << (st.amplitudes.empty() ? num(g.amplitude) : numberList(st.amplitudes))
     << "\n  min_explained: " << num(g.min_explained) << "\n  pairs: " << g.pairs;
  // Only when set, so that a study written before it keeps its hash.
  if (st.pairs_undecided > 0) os << "\n  pairs_undecided: " << st.pairs_undecided;
  os << "\n  seed: " << g.seed << "\n  lead: " << g.lead << "\n  strides: " << g.strides
     << "\n  horizon: " << g.horizon << "\n  states: "
     << flowList(g.states, [](const std::string& state) { return state; }) << "\n";
}

// Only when on, so that a study without a basin keeps its checkpoint hash.
void writeBasin(std::ostream& os, const BasinSpec& b) {
  if (b.starts == 0) return;
  os << "basin:\n  starts: " << b.starts << "\n  seed: " << b.seed << "\n  spread: {";
  for (const auto& s : b.spread) os << (&s == &b.spread.front() ? "" : ", ") << s.state << ": " << num(s.half_width);
  os << "}\n  strides: " << b.strides << "\n  period_max: " << b.period_max
     << "\n  return_tolerance: " << num(b.return_tolerance) << "\n  recurrence: " << num(b.recurrence)
     << "\n  plot_axes: " << flowList(b.plot_axes, [](const std::string& a) { return a; })
     << "\n  check_starts: " << b.check_starts << "\n";
  if (b.envelope_margin > 0) os << "  envelope_margin: " << num(b.envelope_margin) << "\n";
  if (!b.states.empty()) os << "  states: " << flowList(b.states, [](const std::string& x) { return x; }) << "\n";
}

void writeConstraints(std::ostream& os, const ConstraintSpec& c) {
  os << "constraints:\n  pitch_max: " << num(c.pitch_max) << "\n  pitch_min: " << num(c.pitch_min)
     << "\n  leg_angle_max: " << num(c.leg_angle_max) << "\n  current_max: " << num(c.current_max)
     << "\n  speed_rms_max: " << num(c.speed_rms_max)
     << "\n  spectral_radius_max: " << num(c.spectral_radius_max) << "\n";
}

void writeAlgorithm(std::ostream& os, const AlgorithmSpec& a) {
  os << "algorithm:\n  name: " << a.name << "\n  max_evaluations: " << a.max_evaluations
     << "\n  seed: " << a.seed << "\n  initial_step: " << num(a.initial_step)
     << "\n  population: " << a.population << "\n  x_tolerance: " << num(a.x_tolerance)
     << "\n  f_tolerance: " << num(a.f_tolerance) << "\n  penalty_weight: "
     << num(a.penalty_weight) << "\n  fd_step: " << num(a.fd_step) << "\n";
}

void writeAcceptance(std::ostream& os, const AcceptanceSpec& ac) {
  os << "acceptance:\n  duration: " << num(ac.duration)
     << "\n  no_fall_up_to: " << num(ac.no_fall_up_to) << "\n  speed_error_max: "
     << num(ac.speed_error_max) << "\n  speed_rms_max: " << num(ac.speed_rms_max)
     << "\n  pitch_max: " << num(ac.pitch_max) << "\n  pitch_min: " << num(ac.pitch_min)
     << "\n  period_min: " << num(ac.period_min) << "\n  period_max: " << num(ac.period_max)
     << "\n  spectral_radius_max: " << num(ac.spectral_radius_max);
  if (!ac.spectral_radius_except.empty())
    os << "\n  spectral_radius_except: " << numberList(ac.spectral_radius_except);
  // Only when set, so that a study written before it keeps its hash.
  if (!ac.push_recovery.empty()) os << "\n  push_recovery:";
  for (const PushRecoverySpec& p : ac.push_recovery)
    os << "\n    - {" << sim::pushYamlFields(p.push) << ", recovery_hops: " << p.recovery_hops
       << ", speed_tolerance: " << num(p.speed_tolerance) << ", judged_hops: " << p.judged_hops
       << "}";
  if (!ac.beat_start.empty())
    os << "\n  beat_start: " << flowList(ac.beat_start, [](const std::string& m) { return m; });
  if (ac.basin_returned_min > 0) os << "\n  basin_returned_min: " << num(ac.basin_returned_min);
  if (ac.basin_check_returned_min > 0)
    os << "\n  basin_check_returned_min: " << num(ac.basin_check_returned_min);
  writeTransitionSpec(os, ac.transition);
  if (!ac.shortfall.empty()) os << "\n  shortfall:";
  for (const auto& sf : ac.shortfall)
    os << "\n    - {speed: " << num(sf.speed) << ", criteria: "
       << flowList(sf.criteria, [](const std::string& c) { return c; })
       << ", reason: " << common::yamlQuoted(sf.reason) << "}";
  os << "\n  reproduce_abs: " << num(ac.reproduce_abs)
     << "\n  reproduce_rel: " << num(ac.reproduce_rel) << "\n";
}

}  // namespace

std::string toYaml(const Study& s) {
  std::ostringstream os;
  os << "# Resolved study (every default filled in), written by hoptune study.\n"
     << "name: " << s.name << "\n"
     << "description: " << common::yamlQuoted(s.description) << "\n"
     << "model: " << common::yamlQuoted(s.model_file) << "\n"
     << "start: " << common::yamlQuoted(s.start_file) << "\n"
     << "parameters:\n";
  for (const auto& p : s.parameters)
    os << "  " << p.key << ": {lower: " << num(p.lower) << ", upper: " << num(p.upper)
       << ", initial: " << num(p.initial) << ", scale: " << (p.log_scale ? "log" : "linear")
       << "}\n";
  writeScenario(os, s);
  writeEnsemble(os, "ensemble", s.ensemble);
  writeEnsemble(os, "held_out", s.held_out);
  writeObjective(os, s.objective);
  writeStability(os, s.stability);
  writeBasin(os, s.basin);
  writeConstraints(os, s.constraints);
  writeAlgorithm(os, s.algorithm);
  writeAcceptance(os, s.acceptance);
  // Only when set, so that a study written before it keeps its hash.
  if (!s.disturbances.empty()) os << "disturbances:\n";
  for (const sim::Disturbance& d : s.disturbances) os << "  - " << sim::disturbanceYaml(d) << "\n";
  return os.str();
}

poincare::AttractorBasinOptions BasinSpec::options(int n) const {
  poincare::AttractorBasinOptions o;
  o.starts = n;
  o.seed = seed;
  o.spread = spread;
  o.strides = strides;
  o.period_max = period_max;
  o.return_tolerance = return_tolerance;
  o.recurrence_tolerance = recurrence;
  o.distance_states = states.empty() ? kenkenBasinDistanceStates() : states;
  return o;
}

const AcceptanceSpec::Shortfall* AcceptanceSpec::shortfallAt(double speed) const {
  for (const auto& sf : shortfall)
    if (std::abs(sf.speed - speed) <= 1e-9) return &sf;
  return nullptr;
}

bool AcceptanceSpec::radiusRequiredAt(double speed) const {
  for (double v : spectral_radius_except)
    if (std::abs(v - speed) <= 1e-9) return false;
  return true;
}

const double* findStudySpeed(const Study& study, double v) {
  for (const double& s : study.speeds)
    if (std::abs(s - v) < 1e-9) return &s;
  return nullptr;
}

std::string studySpeedList(const Study& study) {
  std::string list;
  for (double s : study.speeds) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", s);
    list += (list.empty() ? "" : ", ") + std::string(b);
  }
  return list;
}

}  // namespace hoptune::optimize
