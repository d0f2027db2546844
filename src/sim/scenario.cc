#include "sim/scenario.h"

#include <yaml-cpp/yaml.h>

#include <set>

namespace hoptune::sim {
namespace {

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& what) const { throw ScenarioError(path_ + ": " + what); }

  void checkKeys(const YAML::Node& node, const std::string& where,
                 const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail("'" + where + "' must be a map");
    for (const auto& kv : node) {
      const auto k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail("unknown key '" + (where.empty() ? k : where + "." + k) + "' (valid keys: " + list +
             ")");
      }
    }
  }

  double number(const YAML::Node& node, const std::string& key, double lo, double hi,
                double fallback, bool required = false) const {
    if (!node[key]) {
      if (required) fail("missing key '" + key + "'");
      return fallback;
    }
    double v;
    try {
      v = node[key].as<double>();
    } catch (const YAML::Exception&) {
      fail("key '" + key + "' must be a number in [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "]");
    }
    if (!(v >= lo && v <= hi))
      fail("key '" + key + "' = " + std::to_string(v) + " is outside [" + std::to_string(lo) +
           ", " + std::to_string(hi) + "]");
    return v;
  }

  std::string text(const YAML::Node& node, const std::string& key, const std::string& fallback,
                   bool required = false) const {
    if (!node[key]) {
      if (required) fail("missing key '" + key + "'");
      return fallback;
    }
    if (!node[key].IsScalar()) fail("key '" + key + "' must be a string");
    return node[key].as<std::string>();
  }

 private:
  std::string path_;
};

}  // namespace

Scenario loadScenario(const std::string& path) {
  Reader r(path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    r.fail("cannot open the scenario file");
  } catch (const YAML::Exception& e) {
    r.fail(std::string("not valid YAML: ") + e.what());
  }
  r.checkKeys(root, "", {"title", "model", "output", "duration", "initial", "input", "snapshots"});
  Scenario s;
  s.title = r.text(root, "title", "");
  s.model = r.text(root, "model", s.model);
  s.output = r.text(root, "output", "", true);
  s.run.duration = r.number(root, "duration", 0.0, 3600.0, 0.0, true);

  if (root["initial"]) {
    const YAML::Node ic = root["initial"];
    r.checkKeys(ic, "initial", {"kind", "drop_height", "leg_length", "forward_speed", "file"});
    const std::string kind = r.text(ic, "kind", "drop");
    if (kind == "drop") {
      s.run.initial.kind = InitialCondition::Kind::kDrop;
    } else if (kind == "standing") {
      s.run.initial.kind = InitialCondition::Kind::kStanding;
    } else if (kind == "file") {
      s.run.initial.kind = InitialCondition::Kind::kFile;
      s.run.initial.state_file = r.text(ic, "file", "", true);
    } else {
      r.fail("key 'initial.kind' = '" + kind + "' is not one of drop, standing, file");
    }
    s.run.initial.drop_height = r.number(ic, "drop_height", 0.0, 2.0, 0.1);
    s.run.initial.leg_length = r.number(ic, "leg_length", 0.31, 0.52, 0.45);
    s.run.initial.forward_speed = r.number(ic, "forward_speed", -5.0, 5.0, 0.0);
  }

  if (root["input"]) {
    const YAML::Node in = root["input"];
    r.checkKeys(in, "input", {"kind", "i1", "i2", "step_time", "frequency", "csv"});
    s.input_kind = r.text(in, "kind", "zero");
    ChannelSchedule::Kind k = ChannelSchedule::Kind::kZero;
    if (s.input_kind == "constant") k = ChannelSchedule::Kind::kConstant;
    else if (s.input_kind == "step") k = ChannelSchedule::Kind::kStep;
    else if (s.input_kind == "sine") k = ChannelSchedule::Kind::kSine;
    else if (s.input_kind == "csv") s.csv = r.text(in, "csv", "", true);
    else if (s.input_kind != "zero")
      r.fail("key 'input.kind' = '" + s.input_kind + "' is not one of zero, constant, step, sine, csv");
    const double i1 = r.number(in, "i1", -0.1, 0.1, 0.0);
    const double i2 = r.number(in, "i2", -0.1, 0.1, 0.0);
    const double t_step = r.number(in, "step_time", 0.0, 3600.0, 0.0);
    const double f = r.number(in, "frequency", 0.0, 1000.0, 1.0);
    for (auto [ch, v] : {std::pair<ChannelSchedule*, double>{&s.hip, i1}, {&s.knee, i2}}) {
      ch->kind = k;
      ch->value = v;
      ch->amplitude = v;
      ch->step_time = t_step;
      ch->frequency = f;
    }
  }
  if (root["snapshots"]) {
    if (!root["snapshots"].IsSequence()) r.fail("key 'snapshots' must be a list of times");
    for (const auto& t : root["snapshots"]) s.snapshots.push_back(t.as<double>());
  }
  return s;
}

}  // namespace hoptune::sim
