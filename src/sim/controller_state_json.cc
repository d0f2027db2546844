#include "sim/controller_state_json.h"

#include <fstream>
#include <stdexcept>

namespace hoptune::sim {
namespace {

using controller::Event;
using controller::FallReason;
using controller::Phase;

nlohmann::json channels(const controller::SensorChannels& c) {
  return {{"x", c.x}, {"z", c.z}, {"phi", c.phi}, {"q1", c.q1}, {"q2", c.q2}, {"q3", c.q3}};
}

// Inverse of controller::toString over the values [0, last].
template <typename Enum>
Enum enumFromName(const std::string& name, Enum last, const std::string& path,
                  const std::string& key) {
  std::string valid;
  for (int k = 0; k <= static_cast<int>(last); ++k) {
    const Enum e = static_cast<Enum>(k);
    if (name == controller::toString(e)) return e;
    valid += (valid.empty() ? "" : ", ") + std::string(controller::toString(e));
  }
  throw std::runtime_error(path + ": controller." + key + " = '" + name +
                           "' is not one of: " + valid);
}

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}

  // Each accessor takes the key's full path below "controller" (for the
  // message) and looks up its last component in `node`.
  double number(const nlohmann::json& node, const std::string& key) const {
    return get(node, key, &nlohmann::json::is_number, "missing or non-numeric").get<double>();
  }
  bool flag(const nlohmann::json& node, const std::string& key) const {
    return get(node, key, &nlohmann::json::is_boolean, "missing or non-boolean").get<bool>();
  }
  std::string text(const nlohmann::json& node, const std::string& key) const {
    return get(node, key, &nlohmann::json::is_string, "missing or non-string")
        .get<std::string>();
  }
  const nlohmann::json& object(const nlohmann::json& node, const std::string& key) const {
    return get(node, key, &nlohmann::json::is_object, "missing object");
  }
  controller::SensorChannels channels(const nlohmann::json& node, const std::string& key) const {
    const nlohmann::json& o = object(node, key);
    return {number(o, key + ".x"),  number(o, key + ".z"),  number(o, key + ".phi"),
            number(o, key + ".q1"), number(o, key + ".q2"), number(o, key + ".q3")};
  }

 private:
  const nlohmann::json& get(const nlohmann::json& node, const std::string& key,
                            bool (nlohmann::json::*is_kind)() const noexcept,
                            const char* problem) const {
    const std::string leaf = key.substr(key.rfind('.') + 1);
    if (!node.contains(leaf) || !(node[leaf].*is_kind)())
      throw std::runtime_error(path_ + ": " + problem + " 'controller." + key + "'");
    return node[leaf];
  }

  std::string path_;
};

}  // namespace

nlohmann::json controllerSnapshotJson(const ControllerSnapshot& snapshot) {
  const controller::FsmState& s = snapshot.fsm;
  return {{"last_sample_time", snapshot.last_sample_time},
          {"phase", controller::toString(s.phase)},
          {"last_event", controller::toString(s.last_event)},
          {"last_event_time", s.last_event_time},
          {"fall_reason", controller::toString(s.fall_reason)},
          {"started", s.started},
          {"t_previous", s.t_previous},
          {"t_touchdown", s.t_touchdown},
          {"t_lift_off", s.t_lift_off},
          {"theta_lift_off", s.theta_lift_off},
          {"r_lift_off", s.r_lift_off},
          {"theta_touchdown", s.theta_touchdown},
          {"stance_time", s.stance_time},
          {"q3dot_was_negative", s.q3dot_was_negative},
          {"estimator",
           {{"initialized", s.estimator.initialized},
            {"previous", channels(s.estimator.previous)},
            {"rate", channels(s.estimator.rate)}}}};
}

std::optional<ControllerSnapshot> parseControllerSnapshot(const nlohmann::json& root,
                                                          const std::string& path) {
  if (!root.contains("controller")) return std::nullopt;
  const nlohmann::json& c = root["controller"];
  if (!c.is_object()) throw std::runtime_error(path + ": 'controller' is not an object");
  const Reader r(path);
  ControllerSnapshot out;
  controller::FsmState& s = out.fsm;
  out.last_sample_time = r.number(c, "last_sample_time");
  s.phase = enumFromName(r.text(c, "phase"), Phase::kFallen, path, "phase");
  s.last_event = enumFromName(r.text(c, "last_event"), Event::kFall, path, "last_event");
  s.last_event_time = r.number(c, "last_event_time");
  s.fall_reason = enumFromName(r.text(c, "fall_reason"), FallReason::kInvalidCommand, path,
                               "fall_reason");
  s.started = r.flag(c, "started");
  s.t_previous = r.number(c, "t_previous");
  s.t_touchdown = r.number(c, "t_touchdown");
  s.t_lift_off = r.number(c, "t_lift_off");
  s.theta_lift_off = r.number(c, "theta_lift_off");
  s.r_lift_off = r.number(c, "r_lift_off");
  s.theta_touchdown = r.number(c, "theta_touchdown");
  s.stance_time = r.number(c, "stance_time");
  s.q3dot_was_negative = r.flag(c, "q3dot_was_negative");
  const nlohmann::json& e = r.object(c, "estimator");
  s.estimator.initialized = r.flag(e, "estimator.initialized");
  s.estimator.previous = r.channels(e, "estimator.previous");
  s.estimator.rate = r.channels(e, "estimator.rate");
  return out;
}

nlohmann::json readStateFileJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the state file");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
  return j;
}

std::optional<ControllerSnapshot> readControllerSnapshot(const std::string& path) {
  return parseControllerSnapshot(readStateFileJson(path), path);
}

}  // namespace hoptune::sim
