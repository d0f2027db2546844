// _hoptune: the compiled half of the Python module `hoptune`
// (python/hoptune/__init__.py holds the documented functions). It calls the
// same library functions as the `hoptune` program: sim::runSimulateSpec
// (simulate), optimize::analyzeGait with a study's stability settings
// (poincare --study), and the strict readers of every input file. Library
// errors about an input (file, key, value, range) become ValueError; the GIL
// is released while a simulation or an analysis runs.
#include <omp.h>
#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/exact_number.h"
#include "common/yaml_reader.h"
#include "controller/fsm_params.h"
#include "optimize/gait_stability.h"
#include "optimize/result_folder.h"
#include "optimize/study.h"
#include "optimize/study_runner.h"
#include "sim/kenken_model.h"
#include "sim/model_params.h"
#include "sim/run_output.h"
#include "sim/scenario.h"
#include "sim/simulate_run.h"

namespace py = pybind11;

namespace hoptune::python {
namespace {

// The defaults of `hoptune simulate` and `hoptune poincare` (apps/hoptune/
// commands.h and simulate_command.cc, where they are flag defaults).
constexpr const char* kDefaultModel = "studies/models/kenken.yaml";
constexpr const char* kDefaultParams = "studies/fsm_baseline.yaml";
// Labels a parameter set given as a dict in messages and summaries.
constexpr const char* kDictSource = "params (dict)";

// A relative data path as given if it exists from the working directory,
// otherwise the same path under the source tree the module was built from,
// as the `hoptune` program resolves its default files (apps/hoptune/main.cc).
std::string resolveDataPath(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute() || fs::exists(path)) return path;
  const fs::path in_tree = fs::path(HOPTUNE_SOURCE_DIR) / path;
  return fs::exists(in_tree) ? in_tree.string() : path;
}

// A parameter set given as {key: number}, read by the one strict reader of
// parameter files: every key required, unknown keys refused, each value in
// its range (controller/fsm_params.h). That reader takes plain keys only; a
// key of other characters, which no field has, is refused here first, so
// that no key can change the structure of the text.
controller::FsmParams paramsFromDict(const std::map<std::string, double>& values) {
  std::string yaml;
  for (const auto& [key, value] : values) {
    if (key.empty() || key.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                             "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") !=
                           std::string::npos)
      throw controller::ParamError(std::string(kDictSource) + ": key " +
                                   nlohmann::json(key).dump() +
                                   " is unknown (valid keys are those of a parameter file, e.g. k_p)");
    yaml += key + ": " + common::formatExact(value) + "\n";
  }
  return controller::fsmParamsFromYaml(yaml, kDictSource);
}

py::dict paramsDict(const controller::FsmParams& p) {
  py::dict d;
  for (const auto& field : controller::kFsmParamFields) d[field.key] = p.*(field.member);
  return d;
}

// A parameter set from a file (path as given, resolved) or a dict, with the
// desired speed overriding xdot_d; `source` names it in the summary.
controller::FsmParams loadParams(const std::optional<std::string>& file,
                                 const std::optional<std::map<std::string, double>>& dict,
                                 std::optional<double> speed, std::string& source) {
  controller::FsmParams p;
  if (dict) {
    source = kDictSource;
    p = paramsFromDict(*dict);
  } else {
    source = file.value_or(kDefaultParams);
    p = controller::readFsmParams(resolveDataPath(source));
  }
  if (speed) p.xdot_d = *speed;
  controller::validate(p, source);
  return p;
}

// The ranges `hoptune simulate` checks its run flags against
// (simulate_command.cc), so that no value can make a run hang or abort.
void checkRange(const char* name, std::optional<double> v, double lo, double hi,
                const char* unit) {
  if (v && !(*v >= lo && *v <= hi))
    throw py::value_error(std::string(name) + ": " + common::formatExact(*v) +
                          " is not a number in [" + common::formatExact(lo) + ", " +
                          common::formatExact(hi) + "] " + unit);
}

py::array_t<double> toArray(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

py::array_t<double> toArray(const ::Eigen::VectorXd& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

// The run's summary as summary.json holds it, and its time series by column
// (the names of timeseries.csv). `command` records the Python call.
py::tuple simulate(std::optional<double> duration, std::optional<std::string> model,
                   std::optional<std::string> scenario, std::optional<std::string> params_file,
                   std::optional<std::map<std::string, double>> params_dict,
                   std::optional<double> speed, std::optional<std::string> initial,
                   std::optional<double> drop_height, std::optional<double> leg_length,
                   std::optional<double> initial_speed, std::optional<double> accuracy,
                   std::optional<std::string> out, const std::vector<std::string>& command) {
  checkRange("duration", duration, 0.0, 3600.0, "s");
  checkRange("drop_height", drop_height, 0.0, 2.0, "m");
  checkRange("leg_length", leg_length, 0.31, 0.52, "m");
  checkRange("initial_speed", initial_speed, -5.0, 5.0, "m/s");
  checkRange("accuracy", accuracy, 1e-12, 0.1, "");
  sim::SimulateSpec spec;
  if (scenario) {
    const std::pair<const char*, bool> set_by_scenario[] = {
        {"duration", duration.has_value()},       {"model", model.has_value()},
        {"initial", initial.has_value()},         {"drop_height", drop_height.has_value()},
        {"leg_length", leg_length.has_value()},   {"initial_speed", initial_speed.has_value()},
        {"accuracy", accuracy.has_value()}};
    for (const auto& [name, given] : set_by_scenario)
      if (given)
        throw py::value_error(std::string(name) + " is set by the scenario file " + *scenario +
                              "; edit the file instead");
    spec = sim::simulateSpecFromScenario(sim::loadScenario(resolveDataPath(*scenario)),
                                         *scenario, resolveDataPath);
  } else {
    spec.model_file = model.value_or(kDefaultModel);
    spec.title = "hoptune simulate (zero)";
    spec.input_kind = "zero";
    sim::RunOptions& o = spec.options;
    if (duration) o.duration = *duration;
    if (accuracy) o.accuracy = *accuracy;
    const std::string init = initial.value_or("drop");
    if (init == "drop") {
      o.initial.kind = sim::InitialCondition::Kind::kDrop;
    } else if (init == "standing") {
      o.initial.kind = sim::InitialCondition::Kind::kStanding;
    } else {
      o.initial.kind = sim::InitialCondition::Kind::kFile;
      o.initial.state_file = resolveDataPath(init);
    }
    if (drop_height && init != "drop") throw py::value_error("drop_height needs initial='drop'");
    if ((leg_length || initial_speed) && o.initial.kind == sim::InitialCondition::Kind::kFile)
      throw py::value_error(
          "leg_length and initial_speed need initial='drop' or 'standing'; a state file sets "
          "the whole state");
    if (drop_height) o.initial.drop_height = *drop_height;
    if (leg_length) o.initial.leg_length = *leg_length;
    if (initial_speed) o.initial.forward_speed = *initial_speed;
  }
  if (params_file || params_dict || speed) {
    spec.controller = "fsm";
    spec.fsm_params = loadParams(params_file, params_dict, speed, spec.params_file);
  }
  const sim::ModelParams params = sim::loadModelParams(resolveDataPath(spec.model_file));
  sim::KenkenModel kenken(params);
  if (spec.options.initial.kind == sim::InitialCondition::Kind::kFile)
    sim::checkStateFile(kenken, spec.options.initial.state_file);
  const std::string revision = optimize::gitRevision(HOPTUNE_SOURCE_DIR);

  std::optional<sim::SimulateOutcome> outcome;
  {
    py::gil_scoped_release unlocked;
    outcome = sim::runSimulateSpec(kenken, params, spec);
  }
  nlohmann::json extra = outcome->extra;
  extra.update({{"command", command},
                {"model_file", spec.model_file},
                {"model_hash", sim::modelHash(params)},
                {"git_revision", revision}});
  nlohmann::json summary;
  if (out) {
    summary = sim::writeRunOutputs(*out, outcome->result, extra);
  } else {
    summary = sim::summaryJson(outcome->result.summary);
    summary.update(extra);
  }
  py::dict columns;
  for (const auto& [name, values] : sim::timeSeriesColumns(outcome->result.samples))
    columns[py::str(name)] = toArray(values);
  return py::make_tuple(
      columns, summary.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
      outcome->notes);
}

// The multipliers and the analysis behind them for one gait. `study_dir`: a
// results folder, whose best set, model and stability settings are used
// (`hoptune poincare --study`); otherwise the parameter set given, with the
// settings of `study_file` or the analysis defaults (gait_stability.h).
py::tuple stability(std::optional<std::string> study_dir, std::optional<std::string> params_file,
                    std::optional<std::map<std::string, double>> params_dict,
                    std::optional<double> speed, std::optional<std::string> model,
                    std::optional<std::string> study_file, bool full,
                    std::optional<int> threads, std::optional<std::string> out) {
  optimize::GaitStabilityOptions options;
  std::string model_file = model.value_or(kDefaultModel);
  if (study_dir) {
    if (params_file || params_dict || study_file)
      throw py::value_error("a results folder brings its best set and study; give a folder, "
                            "or params with an optional study file");
    const std::string dir = resolveDataPath(*study_dir);
    const optimize::Study study =
        optimize::loadStudy(optimize::resultStudyFile(dir), resolveDataPath);
    params_file = optimize::resultBestParams(dir);
    if (!model) model_file = study.model_file;
    options = optimize::gaitStabilityOptions(study, true);
  } else if (study_file) {
    options = optimize::gaitStabilityOptions(
        optimize::loadStudy(resolveDataPath(*study_file), resolveDataPath), true);
  }
  options.step_study = full;
  options.check_decay = full;
  if (threads && (*threads < 1 || *threads > 256))
    throw py::value_error("threads: " + std::to_string(*threads) + " is not in [1, 256]");

  std::string source;
  // The speed overrides xdot_d only for the analysis, as in `hoptune poincare`.
  const controller::FsmParams p = loadParams(params_file, params_dict, std::nullopt, source);
  const double v = speed.value_or(p.xdot_d);
  {
    controller::FsmParams at_speed = p;
    at_speed.xdot_d = v;
    controller::validate(at_speed, source);
  }
  const sim::ModelParams model_params = sim::loadModelParams(resolveDataPath(model_file));
  std::optional<optimize::GaitStability> g;
  {
    py::gil_scoped_release unlocked;
    const int before = omp_get_max_threads();
    if (threads) omp_set_num_threads(*threads);
    g = optimize::analyzeGait(model_params, p, v, options);
    omp_set_num_threads(before);
  }
  if (out)
    optimize::writeStabilityReport(*g, model_params, p, options, source, model_file, *out);
  const nlohmann::json report = optimize::stabilityJson(*g, model_params, source);

  py::dict r;
  r["ok"] = g->ok;
  r["failure"] = g->failure;
  r["method"] = optimize::toString(g->method);
  r["speed"] = v;
  r["params_file"] = source;
  r["model_file"] = model_file;
  std::vector<std::complex<double>> multipliers;
  if (g->ok)
    for (const auto& m : g->report.floquet.multipliers) multipliers.push_back(m.value);
  r["multipliers"] = py::array_t<std::complex<double>>(
      static_cast<py::ssize_t>(multipliers.size()), multipliers.data());
  r["spectral_radius"] = g->spectral_radius();
  // As the report (stabilityMarkdown): a Newton analysis without a fixed
  // point (scaled residual above 1e-3) claims no verdict.
  const bool has_cycle = g->ok && g->hasCycle(1e-3);
  r["has_cycle"] = has_cycle;
  r["no_cycle_reason"] = g->noCycleReason(1e-3);
  if (g->ok && (has_cycle || g->method == optimize::StabilityMethod::kRegression))
    r["verdict"] = poincare::toString(g->report.floquet.verdict);
  else
    r["verdict"] = py::none();
  r["states"] = g->report.names;
  r["fixed_point"] = toArray(g->report.fixed_point.x);
  r["period"] = g->ok ? g->report.fixed_point.period : std::nan("");
  r["residual"] = g->residual();
  if (g->ok && g->method == optimize::StabilityMethod::kRegression)
    r["radius_interval"] = py::make_tuple(g->regression.radius_lower, g->regression.radius_upper);
  else
    r["radius_interval"] = py::none();
  return py::make_tuple(r, report.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

// A YAML node as Python values: maps to dicts, sequences to lists, quoted
// scalars to str, plain ones to bool, None, int, float (the exact-number
// grammar of every input file) or str.
py::object fromYaml(const YAML::Node& node) {
  if (node.IsMap()) {
    py::dict d;
    for (const auto& kv : node) d[py::str(kv.first.as<std::string>())] = fromYaml(kv.second);
    return std::move(d);
  }
  if (node.IsSequence()) {
    py::list l;
    for (const auto& item : node) l.append(fromYaml(item));
    return std::move(l);
  }
  if (node.IsNull()) return py::none();
  const std::string text = node.as<std::string>();
  if (node.Tag() == "!") return py::str(text);
  if (text == "true") return py::bool_(true);
  if (text == "false") return py::bool_(false);
  double value = 0;
  if (common::parseExact(text, value)) {
    if (text.find_first_not_of("+-0123456789") == std::string::npos && std::abs(value) < 9e15)
      return py::int_(static_cast<long long>(value));
    return py::float_(value);
  }
  return py::str(text);
}

// The resolved study of a results folder (every default filled in, as
// study.yaml records it) and the file it was read from.
py::tuple studySettings(const std::string& dir) {
  const std::string file = optimize::resultStudyFile(resolveDataPath(dir));
  const optimize::Study study = optimize::loadStudy(file, resolveDataPath);
  return py::make_tuple(fromYaml(YAML::Load(optimize::toYaml(study))), file);
}

}  // namespace
}  // namespace hoptune::python

PYBIND11_MODULE(_hoptune, m) {
  using namespace hoptune;
  m.doc() = "Compiled part of the hoptune Python module; use `import hoptune`.";
  // An input the library refuses names its file, key, value and range:
  // ValueError with that message. Anything else is a RuntimeError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const controller::ParamError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const common::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const sim::ModelParamError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const optimize::StudyError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.def("simulate", &python::simulate, py::arg("duration"), py::arg("model"),
        py::arg("scenario"), py::arg("params_file"), py::arg("params_dict"), py::arg("speed"),
        py::arg("initial"), py::arg("drop_height"), py::arg("leg_length"),
        py::arg("initial_speed"), py::arg("accuracy"), py::arg("out"), py::arg("command"));
  m.def("stability", &python::stability, py::arg("study_dir"), py::arg("params_file"),
        py::arg("params_dict"), py::arg("speed"), py::arg("model"), py::arg("study_file"),
        py::arg("full"), py::arg("threads"), py::arg("out"));
  m.def(
      "read_params",
      [](const std::string& path) {
        return python::paramsDict(controller::readFsmParams(python::resolveDataPath(path)));
      },
      py::arg("path"));
  m.def(
      "check_params",
      [](const std::map<std::string, double>& values) {
        return python::paramsDict(python::paramsFromDict(values));
      },
      py::arg("values"));
  m.def("study_settings", &python::studySettings, py::arg("dir"));
  m.def(
      "best_params_file",
      [](const std::string& dir) {
        return optimize::resultBestParams(python::resolveDataPath(dir));
      },
      py::arg("dir"));
  m.def(
      "resolve_data_path", [](const std::string& path) { return python::resolveDataPath(path); },
      py::arg("path"));
  m.attr("__version__") = HOPTUNE_VERSION;
}
