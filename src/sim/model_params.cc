#include "sim/model_params.h"
#include "common/exact_number.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <vector>

namespace hoptune::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// One scalar field of the model file: where it lives, its unit and range.
struct Field {
  const char* section;
  const char* key;
  const char* unit;
  double lo, hi;
  bool lo_open, hi_open;
};

/// Calls `f(field, value_ref)` for every field, in file order. One table
/// serves reading, writing and validation, so the three cannot disagree.
template <class P, class F>
void forEachField(P& p, F&& f) {
  // body
  f(Field{"body", "mass", "kg", 0, 100, true, false}, p.body.mass);
  f(Field{"body", "inertia_about_hip", "kg*m^2", 0, 10, true, false}, p.body.inertia_about_hip);
  f(Field{"body", "com_x", "m", -0.5, 0.5, false, false}, p.body.com_x);
  f(Field{"body", "com_z", "m", -0.5, 0.5, false, false}, p.body.com_z);
  f(Field{"body", "length", "m", 0, 2, true, false}, p.body.length);
  f(Field{"body", "tail_x", "m", -1, 0, false, false}, p.body.tail_x);
  // leg links
  f(Field{"thigh", "mass", "kg", 0, 20, true, false}, p.leg.thigh.mass);
  f(Field{"thigh", "length", "m", 0, 1, true, false}, p.leg.thigh.length);
  f(Field{"thigh", "com_fraction", "-", 0, 1, false, false}, p.leg.thigh.com_fraction);
  f(Field{"shank", "mass", "kg", 0, 20, true, false}, p.leg.shank.mass);
  f(Field{"shank", "length", "m", 0, 1, true, false}, p.leg.shank.length);
  f(Field{"shank", "com_fraction", "-", 0, 1, false, false}, p.leg.shank.com_fraction);
  f(Field{"foot", "mass", "kg", 0, 20, true, false}, p.leg.foot.mass);
  f(Field{"foot", "length", "m", 0, 1, true, false}, p.leg.foot.length);
  f(Field{"foot", "com_fraction", "-", 0, 1, false, false}, p.leg.foot.com_fraction);
  // leg spring and stops
  f(Field{"leg", "spring_stiffness", "N/m", 0, 1e6, false, false}, p.leg.spring_stiffness);
  f(Field{"leg", "spring_damping", "N*s/m", 0, 1e4, false, false}, p.leg.spring_damping);
  f(Field{"leg", "spring_solid_stiffness", "N/m", 0, 1e9, false, false}, p.leg.spring_solid_stiffness);
  f(Field{"leg", "spring_solid_damping", "N*s/m", 0, 1e5, false, false}, p.leg.spring_solid_damping);
  f(Field{"leg", "spring_lever", "m", 0, 0.18, true, false}, p.leg.spring_lever);
  f(Field{"leg", "hip_min", "rad", -2, 0, false, false}, p.leg.hip_min);
  f(Field{"leg", "hip_max", "rad", 0, 2, false, false}, p.leg.hip_max);
  f(Field{"leg", "knee_min", "rad", -3, 0, false, false}, p.leg.knee_min);
  f(Field{"leg", "knee_max", "rad", -3, 0, false, false}, p.leg.knee_max);
  f(Field{"leg", "ankle_min", "rad", -3.1, 0, false, false}, p.leg.ankle_min);
  f(Field{"leg", "ankle_max", "rad", -3.1, 0, false, false}, p.leg.ankle_max);
  f(Field{"leg", "stop_stiffness", "N*m/rad", 0, 1e6, false, false}, p.leg.stop_stiffness);
  f(Field{"leg", "stop_damping", "N*m*s/rad", 0, 1e4, false, false}, p.leg.stop_damping);
  // contact
  f(Field{"contact", "stiffness", "N/m^1.5", 0, 1e9, true, false}, p.contact.stiffness);
  f(Field{"contact", "dissipation", "s/m", 0, 10, false, false}, p.contact.dissipation);
  f(Field{"contact", "friction", "-", 0, 3, false, false}, p.contact.friction);
  f(Field{"contact", "slip_velocity", "m/s", 0, 1, true, false}, p.contact.slip_velocity);
  f(Field{"contact", "switch_threshold", "N", 0, 200, false, false}, p.contact.switch_threshold);
  f(Field{"contact", "tangential_stiffness", "N/m", 0, 1e8, true, false},
    p.contact.tangential_stiffness);
  f(Field{"contact", "tangential_damping", "N*s/m", 0, 1e5, true, false},
    p.contact.tangential_damping);
  // hydraulics
  auto& h = p.hydraulics;
  f(Field{"hydraulics", "supply_pressure", "Pa", 0, 40e6, true, false}, h.supply_pressure);
  f(Field{"hydraulics", "tank_pressure", "Pa", -0.1e6, 5e6, false, false}, h.tank_pressure);
  f(Field{"hydraulics", "vapour_pressure", "Pa", -0.101325e6, 0, false, false}, h.vapour_pressure);
  f(Field{"hydraulics", "relief_pressure", "Pa", 0, 50e6, true, false}, h.relief_pressure);
  f(Field{"hydraulics", "relief_conductance", "m^3/(s*Pa)", 0, 1e-6, true, false}, h.relief_conductance);
  f(Field{"hydraulics", "bulk_modulus", "Pa", 1e7, 3e9, true, false}, h.bulk_modulus);
  f(Field{"hydraulics", "air_knee_pressure", "Pa", 0, 5e6, true, false}, h.air_knee_pressure);
  f(Field{"hydraulics", "rated_current", "A", 0, 1, true, false}, h.rated_current);
  f(Field{"hydraulics", "valve_frequency", "Hz", 1, 5000, true, false}, h.valve_frequency);
  f(Field{"hydraulics", "valve_damping", "-", 0, 5, true, false}, h.valve_damping);
  f(Field{"hydraulics", "rated_flow", "m^3/s", 0, 1e-2, true, false}, h.rated_flow);
  f(Field{"hydraulics", "rated_drop", "Pa", 0, 40e6, true, false}, h.rated_drop);
  f(Field{"hydraulics", "flow_regularisation", "Pa", 0, 1e6, true, false}, h.flow_regularisation);
  f(Field{"hydraulics", "bore_diameter", "m", 0, 0.2, true, false}, h.bore_diameter);
  f(Field{"hydraulics", "rod_diameter", "m", 0, 0.2, false, true}, h.rod_diameter);
  f(Field{"hydraulics", "stroke", "m", 0, 1, true, false}, h.stroke);
  f(Field{"hydraulics", "dead_volume", "m^3", 0, 1e-3, true, false}, h.dead_volume);
  f(Field{"hydraulics", "internal_leakage", "m^3/(s*Pa)", 0, 1e-9, false, false}, h.internal_leakage);
  f(Field{"hydraulics", "external_leakage", "m^3/(s*Pa)", 0, 1e-9, false, false}, h.external_leakage);
  f(Field{"hydraulics", "piston_mass", "kg", 0, 10, false, false}, h.piston_mass);
  f(Field{"hydraulics", "coulomb_friction", "N", 0, 1000, false, false}, h.coulomb_friction);
  f(Field{"hydraulics", "viscous_friction", "N*s/m", 0, 1e5, false, false}, h.viscous_friction);
  f(Field{"hydraulics", "friction_velocity", "m/s", 0, 1, true, false}, h.friction_velocity);
  f(Field{"hydraulics", "moment_arm", "m", 0, 0.5, true, false}, h.moment_arm);
  f(Field{"hydraulics", "stroke_margin", "m", 0, 0.1, false, false}, h.stroke_margin);
  // simulation
  auto& s = p.simulation;
  f(Field{"simulation", "gravity", "m/s^2", 0, 30, false, false}, s.gravity);
  f(Field{"simulation", "accuracy", "-", 1e-12, 1e-1, false, false}, s.accuracy);
  f(Field{"simulation", "control_period", "s", 0, 0.1, true, false}, s.control_period);
  f(Field{"simulation", "output_interval", "s", 0, 1, true, false}, s.output_interval);
  f(Field{"simulation", "fall_hip_height", "m", 0, 1, false, false}, s.fall_hip_height);
  f(Field{"simulation", "fall_pitch", "rad", 0, 3.2, true, false}, s.fall_pitch);
}

/// One named choice of the model file: its section, key and valid names.
struct Choice {
  const char* section;
  const char* key;
  std::vector<std::string> names;  ///< In enum order.
};

/// Calls `f(choice, index_ref)` for every choice field; `index_ref` is the
/// enum's underlying value. Written first in its section by toYaml().
template <class P, class F>
void forEachChoice(P& p, F&& f) {
  int friction = static_cast<int>(p.contact.friction_model);
  f(Choice{"contact", "friction_model", {"regularized", "stiction"}}, friction);
  p.contact.friction_model = static_cast<FrictionModel>(friction);
  int scheme = static_cast<int>(p.simulation.integrator);
  f(Choice{"simulation", "integrator", {"rkm", "sampled"}}, scheme);
  p.simulation.integrator = static_cast<IntegratorScheme>(scheme);
}

std::string choiceList(const Choice& c) {
  std::string list;
  for (const auto& n : c.names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

std::string rangeText(const Field& f) {
  std::ostringstream os;
  os << (f.lo_open ? "(" : "[") << f.lo << ", " << f.hi << (f.hi_open ? ")" : "]")
     << " " << f.unit;
  return os.str();
}

bool inRange(const Field& f, double v) {
  if (!std::isfinite(v)) return false;
  if (f.lo_open ? v <= f.lo : v < f.lo) return false;
  if (f.hi_open ? v >= f.hi : v > f.hi) return false;
  return true;
}

[[noreturn]] void fail(const std::string& origin, const std::string& what) {
  throw ModelParamError(origin + ": " + what);
}

void checkRules(const ModelParams& p, const std::string& origin) {
  const auto& h = p.hydraulics;
  const auto& l = p.leg;
  if (h.rod_diameter >= h.bore_diameter)
    fail(origin, "key 'hydraulics.rod_diameter' = " + common::formatExactPlain(h.rod_diameter) +
                     " must be smaller than hydraulics.bore_diameter = " +
                     common::formatExactPlain(h.bore_diameter));
  if (h.relief_pressure <= h.supply_pressure)
    fail(origin, "key 'hydraulics.relief_pressure' = " + common::formatExactPlain(h.relief_pressure) +
                     " must exceed hydraulics.supply_pressure = " +
                     common::formatExactPlain(h.supply_pressure));
  if (h.vapour_pressure >= h.tank_pressure)
    fail(origin, "key 'hydraulics.vapour_pressure' = " + common::formatExactPlain(h.vapour_pressure) +
                     " must be below hydraulics.tank_pressure = " +
                     common::formatExactPlain(h.tank_pressure));
  auto checkOrder = [&](const char* lo_key, double lo, const char* hi_key, double hi) {
    if (lo >= hi)
      fail(origin, std::string("key 'leg.") + lo_key + "' = " + common::formatExactPlain(lo) +
                       " must be below leg." + hi_key + " = " + common::formatExactPlain(hi));
  };
  checkOrder("hip_min", l.hip_min, "hip_max", l.hip_max);
  checkOrder("knee_min", l.knee_min, "knee_max", l.knee_max);
  checkOrder("ankle_min", l.ankle_min, "ankle_max", l.ankle_max);
  // Each joint's travel must fit inside the cylinder stroke.
  auto checkStroke = [&](const char* joint, double range) {
    const double need = h.moment_arm * range + 2 * h.stroke_margin;
    if (need > h.stroke)
      fail(origin, std::string("key 'hydraulics.stroke' = ") + common::formatExactPlain(h.stroke) +
                       " is shorter than the " + joint + " travel needs (" + common::formatExactPlain(need) +
                       " m = moment_arm * joint range + 2 * stroke_margin)");
  };
  checkStroke("hip", l.hip_max - l.hip_min);
  checkStroke("knee", l.knee_max - l.knee_min);
  // The body's inertia about its CM must stay positive (parallel-axis theorem).
  const double c2 = p.body.com_x * p.body.com_x + p.body.com_z * p.body.com_z;
  if (p.body.inertia_about_hip <= p.body.mass * c2)
    fail(origin, "key 'body.inertia_about_hip' = " + common::formatExactPlain(p.body.inertia_about_hip) +
                     " must exceed body.mass * |com|^2 = " + common::formatExactPlain(p.body.mass * c2));
}

}  // namespace

double HydraulicParams::capArea() const { return kPi * bore_diameter * bore_diameter / 4; }
double HydraulicParams::rodArea() const {
  return capArea() - kPi * rod_diameter * rod_diameter / 4;
}
double HydraulicParams::flowGain() const {
  // The catalogue's rated flow is measured across both lands in series, so
  // each land drops half of rated_drop.
  return rated_flow / std::sqrt(rated_drop / 2);
}

void validate(const ModelParams& params, const std::string& origin) {
  forEachField(const_cast<ModelParams&>(params), [&](const Field& f, double& v) {
    if (!inRange(f, v))
      fail(origin, std::string("key '") + f.section + "." + f.key + "' = " + common::formatExactPlain(v) +
                       " is outside the valid range " + rangeText(f));
  });
  checkRules(params, origin);
}

ModelParams parseModelParams(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    fail(origin, std::string("not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) fail(origin, "the top level must be a map of sections");

  ModelParams p;
  std::map<std::string, std::set<std::string>> known;
  forEachField(p, [&](const Field& f, double&) { known[f.section].insert(f.key); });
  forEachChoice(p, [&](const Choice& c, int&) { known[c.section].insert(c.key); });

  for (const auto& sec : root) {
    const auto name = sec.first.as<std::string>();
    auto it = known.find(name);
    if (it == known.end()) {
      std::string list;
      for (const auto& [k, _] : known) list += (list.empty() ? "" : ", ") + k;
      fail(origin, "unknown section '" + name + "' (valid sections: " + list + ")");
    }
    if (!sec.second.IsMap()) fail(origin, "section '" + name + "' must be a map");
    for (const auto& kv : sec.second) {
      const auto key = kv.first.as<std::string>();
      if (!it->second.count(key)) {
        std::string list;
        for (const auto& k : it->second) list += (list.empty() ? "" : ", ") + k;
        fail(origin, "unknown key '" + name + "." + key + "' (valid keys: " + list + ")");
      }
    }
  }

  forEachChoice(p, [&](const Choice& c, int& index) {
    const std::string full = std::string(c.section) + "." + c.key;
    const YAML::Node sec = root[c.section];
    if (!sec || !sec[c.key])
      fail(origin, "missing key '" + full + "' (one of: " + choiceList(c) + ")");
    const YAML::Node node = sec[c.key];
    const std::string name = node.IsScalar() ? node.Scalar() : std::string("<not a name>");
    for (std::size_t i = 0; i < c.names.size(); ++i)
      if (c.names[i] == name) {
        index = static_cast<int>(i);
        return;
      }
    fail(origin, "key '" + full + "' = '" + name + "' is not one of: " + choiceList(c));
  });

  forEachField(p, [&](const Field& f, double& v) {
    const std::string full = std::string(f.section) + "." + f.key;
    const YAML::Node sec = root[f.section];
    if (!sec || !sec[f.key])
      fail(origin, "missing key '" + full + "' (valid range " + rangeText(f) + ")");
    const YAML::Node node = sec[f.key];
    if (!node.IsScalar())
      fail(origin, "key '" + full + "' must be a number, valid range " + rangeText(f));
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(origin, "key '" + full + "' = '" + node.Scalar() +
                       "' is not a number (valid range " + rangeText(f) + ")");
    }
    if (!inRange(f, v))
      fail(origin, "key '" + full + "' = " + common::formatExactPlain(v) + " is outside the valid range " +
                       rangeText(f));
  });
  checkRules(p, origin);
  return p;
}

ModelParams loadModelParams(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open the model file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseModelParams(buffer.str(), path);
}

std::string toYaml(const ModelParams& params) {
  std::ostringstream os;
  std::string section;
  ModelParams copy = params;
  forEachField(copy, [&](const Field& f, double& v) {
    if (section != f.section) {
      section = f.section;
      os << section << ":\n";
      forEachChoice(copy, [&](const Choice& c, int& index) {
        if (section == c.section) os << "  " << c.key << ": " << c.names.at(index) << "\n";
      });
    }
    os << "  " << f.key << ": " << common::formatExactPlain(v) << "  # " << f.unit << "\n";
  });
  return os.str();
}

const char* toString(FrictionModel m) {
  return m == FrictionModel::kRegularized ? "regularized" : "stiction";
}

const char* toString(IntegratorScheme s) {
  return s == IntegratorScheme::kRkm ? "rkm" : "sampled";
}

std::string modelHash(const ModelParams& params) {
  const std::string text = toYaml(params);
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  std::ostringstream os;
  os << std::hex << std::setw(16) << std::setfill('0') << h;
  return os.str();
}

std::vector<std::string> modelFieldNames() {
  std::vector<std::string> names;
  ModelParams p;
  forEachField(p, [&](const Field& f, double&) {
    names.push_back(std::string(f.section) + "." + f.key);
  });
  return names;
}

double* findModelField(ModelParams& params, const std::string& name) {
  double* found = nullptr;
  forEachField(params, [&](const Field& f, double& v) {
    if (!found && name == std::string(f.section) + "." + f.key) found = &v;
  });
  return found;
}

}  // namespace hoptune::sim
