#include "sim/model_params.h"

#include <cmath>
#include <cstdint>
#include <iomanip>
#include <map>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <vector>

#include "common/exact_number.h"
#include "common/yaml_reader.h"

namespace hoptune::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// How the model file writes numbers, in values, ranges and messages.
constexpr common::NumberFormat kFormat = common::formatExactPlain;

/// Calls `f(section, field, value)` for every number of the file, in file
/// order: `field` its record and `value` a reference into `model`, const
/// when `model` is. One table serves reading, writing and validation, so the
/// three cannot disagree.
template <class Model, class F>
void forEachField(Model& model, F&& f) {
  forEachModelSection(model, [&](const char* section, const auto& fields, auto& part) {
    for (const auto& field : fields) f(section, field, part.*(field.member));
  });
}

/// One named choice of the model file: its section, key, valid names and
/// meaning.
struct Choice {
  const char* section;
  const char* key;
  std::vector<std::string> names;  ///< In enum order.
  const char* doc;
};

/// Calls `f(choice, value)` for every choice field; `value` is a reference
/// to the enum in `model`, const when `model` is. Written first in its
/// section by toYaml().
template <class Model, class F>
void forEachChoice(Model& model, F&& f) {
  f(Choice{"contact",
           "friction_model",
           {"regularized", "stiction"},
           "How the toe's tangential force is modelled: regularized (Coulomb's law smoothed "
           "over slip_velocity) or stiction (an elastic anchor that holds a stuck toe)."},
    model.contact.friction_model);
  f(Choice{"simulation",
           "integrator",
           {"rkm", "sampled"},
           "Integration scheme: rkm (Simbody's Runge–Kutta–Merson, the reference) or sampled "
           "(the project's embedded Runge–Kutta from controller sample to controller sample; "
           "docs/simulation.md)."},
    model.simulation.integrator);
}

/// The position of a choice's value in Choice::names.
template <class Enum>
std::size_t index(Enum value) {
  return static_cast<std::size_t>(value);
}

std::string choiceList(const Choice& c) {
  std::string list;
  for (const auto& n : c.names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

template <class Struct>
std::string rangeText(const common::Field<Struct>& field) {
  return common::rangeText(field, kFormat);
}

[[noreturn]] void fail(const std::string& origin, const std::string& what) {
  throw ModelParamError(origin + ": " + what);
}

// Refuses `value` of `section`.`field` unless it lies in the field's range.
template <class Struct>
void checkRange(const std::string& origin, const char* section, const common::Field<Struct>& field,
                double value) {
  if (!common::inRange(field, value))
    fail(origin, std::string("key '") + section + "." + field.key + "' = " + kFormat(value) +
                     " is outside the valid range " + rangeText(field));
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
  forEachField(params, [&](const char* section, const auto& field, double value) {
    checkRange(origin, section, field, value);
  });
  checkRules(params, origin);
}

namespace {

/// The readers of the sections of `root`, by name, each of its keys marked
/// as known, after the keys nobody reads have been refused: an unknown or
/// misspelt key is reported as itself before any missing key.
std::map<std::string, common::YamlMap> sectionReaders(common::YamlMap& root, ModelParams& p) {
  std::map<std::string, common::YamlMap> sections;
  auto section = [&](const char* name) -> common::YamlMap& {
    auto it = sections.find(name);
    if (it == sections.end()) it = sections.emplace(name, root.map(name)).first;
    return it->second;
  };
  forEachModelSection(p, [&](const char* name, const auto& fields, auto&) {
    for (const auto& field : fields) section(name).has(field.key);
  });
  forEachChoice(p, [&](const Choice& c, auto) { section(c.section).has(c.key); });
  root.finish();
  for (const auto& [name, reader] : sections) reader.finish();
  return sections;
}

ModelParams readModel(common::YamlMap root, const std::string& origin) {
  ModelParams p;
  std::map<std::string, common::YamlMap> sections = sectionReaders(root, p);
  forEachChoice(p, [&](const Choice& c, auto& value) {
    common::YamlMap& sec = sections.at(c.section);
    if (!sec.has(c.key)) sec.fail(sec.full(c.key), "is missing (one of: " + choiceList(c) + ")");
    const std::string name = sec.choice(c.key, "", c.names);
    for (std::size_t i = 0; i < c.names.size(); ++i)
      if (c.names[i] == name) value = static_cast<std::remove_reference_t<decltype(value)>>(i);
  });
  forEachModelSection(p, [&](const char* name, const auto& fields, auto& part) {
    for (const auto& field : fields) part.*(field.member) = sections.at(name).field(field, kFormat);
  });
  checkRules(p, origin);
  return p;
}

}  // namespace

ModelParams parseModelParams(const std::string& yaml_text, const std::string& origin) {
  return common::rethrowAs<ModelParamError>([&] {
    return readModel(common::YamlMap(common::parseYamlMap(yaml_text, origin), origin), origin);
  });
}

ModelParams loadModelParams(const std::string& path) {
  return parseModelParams(
      common::rethrowAs<ModelParamError>([&] { return common::readInputFile(path); }), path);
}

std::string toYaml(const ModelParams& params) {
  std::ostringstream os;
  std::string current;
  forEachField(params, [&](const char* section, const auto& field, double value) {
    if (current != section) {
      current = section;
      os << current << ":\n";
      forEachChoice(params, [&](const Choice& c, auto choice) {
        if (current == c.section) os << "  " << c.key << ": " << c.names.at(index(choice)) << "\n";
      });
    }
    os << "  " << field.key << ": " << kFormat(value) << "  # " << field.unit << "\n";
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
  const ModelParams defaults;
  forEachField(defaults, [&](const char* section, const auto& field, double) {
    names.push_back(std::string(section) + "." + field.key);
  });
  return names;
}

double* findModelField(ModelParams& params, const std::string& name) {
  double* found = nullptr;
  forEachField(params, [&](const char* section, const auto& field, double& value) {
    if (!found && name == std::string(section) + "." + field.key) found = &value;
  });
  return found;
}

std::vector<common::ReferenceRow> modelParamsReference() {
  const ModelParams defaults;
  std::vector<common::ReferenceRow> rows;
  forEachModelSection(defaults, [&](const char* section, const auto& fields, const auto& part) {
    forEachChoice(defaults, [&](const Choice& c, auto choice) {
      if (std::string_view(section) == c.section) {
        rows.push_back({std::string(c.section) + "." + c.key, "-", "one of: " + choiceList(c),
                        c.names.at(index(choice)), c.doc});
      }
    });
    common::appendReferenceRows(rows, fields, part, std::string(section) + ".", kFormat);
  });
  return rows;
}

}  // namespace hoptune::sim
