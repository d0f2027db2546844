#include "sim/scenario.h"

#include <utility>

#include "common/yaml_reader.h"
#include "sim/disturbance.h"

namespace hoptune::sim {
namespace {

void readInitial(common::YamlMap ic, InitialCondition& initial) {
  const std::string kind = ic.choice("kind", "drop", {"drop", "standing", "file"});
  if (kind == "drop") {
    initial.kind = InitialCondition::Kind::kDrop;
  } else if (kind == "standing") {
    initial.kind = InitialCondition::Kind::kStanding;
  } else {
    initial.kind = InitialCondition::Kind::kFile;
    initial.state_file = ic.text("file", "", true);
  }
  if (kind != "file") ic.child("file");  // known, unused
  initial.drop_height = ic.number("drop_height", 0.1, 0.0, 2.0);
  initial.leg_length = ic.number("leg_length", 0.45, 0.31, 0.52);
  initial.forward_speed = ic.number("forward_speed", 0.0, -5.0, 5.0);
  ic.finish();
}

void readInput(common::YamlMap in, Scenario& s) {
  s.input_kind = in.choice("kind", "zero", {"zero", "constant", "step", "sine", "csv"});
  ChannelSchedule::Kind k = ChannelSchedule::Kind::kZero;
  if (s.input_kind == "constant") k = ChannelSchedule::Kind::kConstant;
  if (s.input_kind == "step") k = ChannelSchedule::Kind::kStep;
  if (s.input_kind == "sine") k = ChannelSchedule::Kind::kSine;
  if (s.input_kind == "csv") s.csv = in.text("csv", "", true);
  in.child("csv");
  const double i1 = in.number("i1", 0.0, -0.1, 0.1);
  const double i2 = in.number("i2", 0.0, -0.1, 0.1);
  const double t_step = in.number("step_time", 0.0, 0.0, 3600.0);
  const double f = in.number("frequency", 1.0, 0.0, 1000.0);
  in.finish();
  for (auto [ch, v] : {std::pair<ChannelSchedule*, double>{&s.hip, i1}, {&s.knee, i2}}) {
    ch->kind = k;
    ch->value = v;
    ch->amplitude = v;
    ch->step_time = t_step;
    ch->frequency = f;
  }
}

Scenario readScenario(const std::string& path) {
  common::YamlMap root(common::parseYamlMap(common::readInputFile(path), path), path);
  Scenario s;
  s.title = root.text("title", "");
  s.model = root.text("model", s.model);
  s.output = root.text("output", "", true);
  s.run.duration = root.number("duration", 0.0, 0.0, 3600.0, true);
  if (root.has("initial")) readInitial(root.map("initial"), s.run.initial);
  if (root.has("input")) readInput(root.map("input"), s);
  if (root.has("snapshots")) {
    const YAML::Node list = root.child("snapshots");
    if (!list.IsSequence()) root.fail("snapshots", "must be a list of times [s]");
    for (std::size_t i = 0; i < list.size(); ++i)
      s.snapshots.push_back(common::readNumber(list[i], path, "snapshots[" + std::to_string(i) + "]",
                                               0.0, 3600.0));
  }
  s.run.disturbances = readDisturbances(root, "disturbances");
  root.finish();
  return s;
}

}  // namespace

Scenario loadScenario(const std::string& path) {
  return common::rethrowAs<ScenarioError>([&] { return readScenario(path); });
}

}  // namespace hoptune::sim
