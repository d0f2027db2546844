// A corpus of malformed inputs made from the field tables (issue 18's
// acceptance: several hundred malformed inputs against every file kind; no
// crash, no hang, no silent acceptance, and every message names the file and
// the key). For each number of the FSM parameter file, the model file and the
// robot's limits file, the value is replaced in turn by: the nearest refused
// value below and above its range (common::nearestOutside), NaN, ±inf, a
// word, a list, a map, an empty value, a quoted number, "1.0.0", "0x10",
// "+-0.1" and "1e999"; the key is also given twice. Each variant must be
// refused with a message holding the file's path and the key. The same is
// done for the scenario and study files with the keys their readers check.
// Nothing here simulates; the whole corpus reads in a few seconds.
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/exact_number.h"
#include "common/field.h"
#include "controller/fsm_params.h"
#include "optimize/study.h"
#include "robot/hardware_limits.h"
#include "robot/robot_limits.h"
#include "sim/model_params.h"
#include "sim/disturbance.h"
#include "sim/scenario.h"
#include "study_test_support.h"

namespace hoptune {
namespace {

using optimize::testing::ScratchDir;
using optimize::testing::sourceResolver;
using optimize::testing::writeFile;

/// The values every number field is tried with, besides its range's
/// nearest refused values.
const std::vector<std::string>& badValues() {
  static const std::vector<std::string> v = {
      ".nan", ".inf", "-.inf", "abc", "[1, 2]", "{a: 1}", "", "'0.5'", "1.0.0", "0x10", "+-0.1",
      "1e999", "~"};
  return v;
}

/// `text` with the value of the first line, at or after `from`, that starts
/// with `prefix` replaced by `value` (up to a comment or the line's end).
/// Empty when there is no such line.
std::string replaceValue(const std::string& text, std::size_t from, const std::string& prefix,
                         const std::string& value) {
  std::size_t at = text.compare(from, prefix.size(), prefix) == 0 ? from : text.find("\n" + prefix, from);
  if (at == std::string::npos) return "";
  if (text[at] == '\n') ++at;
  const std::size_t v = at + prefix.size();
  const std::size_t eol = text.find('\n', v);
  std::size_t end = text.find("  #", v);
  if (end == std::string::npos || end > eol) end = eol;
  return text.substr(0, v) + value + text.substr(end);
}

/// `text` with the line at `from` that starts with `prefix` given twice.
std::string duplicateLine(const std::string& text, std::size_t from, const std::string& prefix) {
  std::size_t at = text.compare(from, prefix.size(), prefix) == 0 ? from : text.find("\n" + prefix, from);
  if (at == std::string::npos) return "";
  if (text[at] == '\n') ++at;
  const std::size_t eol = text.find('\n', at);
  const std::string line = text.substr(at, eol - at + 1);
  return text.substr(0, eol + 1) + line + text.substr(eol + 1);
}

struct Variant {
  std::string what;  ///< e.g. "k_p = .nan"
  std::string key;   ///< What the message must name.
  std::string text;
};

/// The variants of one number field whose line is `prefix` (e.g. "k_p: " or
/// "  mass: " after section `from`), with the refused values of its range.
template <class Struct>
void addFieldVariants(const std::string& base, std::size_t from, const std::string& prefix,
                      const common::Field<Struct>& f, const std::string& key,
                      std::vector<Variant>& out) {
  std::vector<std::string> values = badValues();
  for (double x : common::nearestOutside(f))
    if (std::isfinite(x)) values.push_back(common::formatExact(x));
  for (const std::string& v : values) {
    const std::string t = replaceValue(base, from, prefix, v);
    ASSERT_FALSE(t.empty()) << "no line '" << prefix << "' for " << key;
    out.push_back({key + " = '" + v + "'", key, t});
  }
  out.push_back({key + " given twice", key, duplicateLine(base, from, prefix)});
}

/// Writes each variant to a file and checks that `read` refuses it with a
/// message naming the file and the key. Returns the number tried.
int expectAllRefused(const std::vector<Variant>& variants, const std::string& dir,
                     const std::string& ext, const std::function<void(const std::string&)>& read) {
  int n = 0;
  for (const Variant& v : variants) {
    const std::string path = dir + "/bad_" + std::to_string(n++) + ext;
    writeFile(path, v.text);
    try {
      read(path);
      ADD_FAILURE() << v.what << ": accepted\n" << v.text;
    } catch (const std::exception& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << v.what << ": the message names no file: " << m;
      EXPECT_NE(m.find(v.key), std::string::npos) << v.what << ": the message names no key: " << m;
    }
  }
  return n;
}

TEST(MalformedCorpusTest, EveryFsmParameterRefusesEveryMalformedValue) {
  ScratchDir dir("malformed-fsm");
  const std::string base = controller::fsmParamsToYaml(controller::FsmParams{});
  writeFile(dir / "base.yaml", base);
  ASSERT_NO_THROW(controller::readFsmParams(dir / "base.yaml"));
  std::vector<Variant> v;
  for (const auto& f : controller::kFsmParamFields)
    addFieldVariants(base, 0, std::string(f.key) + ": ", f, f.key, v);
  const int n = expectAllRefused(v, dir.path(), ".yaml", [](const std::string& p) { controller::readFsmParams(p); });
  EXPECT_GE(n, 33 * 14);
}

TEST(MalformedCorpusTest, EveryModelNumberRefusesEveryMalformedValue) {
  ScratchDir dir("malformed-model");
  const std::string base = sim::toYaml(sim::ModelParams{});
  writeFile(dir / "base.yaml", base);
  ASSERT_NO_THROW(sim::loadModelParams(dir / "base.yaml"));
  std::vector<Variant> v;
  sim::ModelParams m;
  sim::forEachModelSection(m, [&](const char* section, const auto& fields, auto&) {
    const std::size_t from = base.find(std::string(section) + ":\n");
    ASSERT_NE(from, std::string::npos) << section;
    for (const auto& f : fields)
      addFieldVariants(base, from, "  " + std::string(f.key) + ": ", f, f.key, v);
  });
  const int n = expectAllRefused(v, dir.path(), ".yaml", [](const std::string& p) { sim::loadModelParams(p); });
  EXPECT_GE(n, 400);
}

TEST(MalformedCorpusTest, EveryRobotLimitRefusesEveryMalformedValue) {
  ScratchDir dir("malformed-limits");
  // The committed limits of Kenken (the defaults leave the model's limits
  // unset until `hoptune export` fills them in).
  const std::string base =
      optimize::testing::readFile(std::string(HOPTUNE_TEST_SOURCE_DIR) + "/config/kenken_robot_limits.yaml");
  writeFile(dir / "base.yaml", base);
  ASSERT_NO_THROW(robot::readRobotLimits(dir / "base.yaml"));
  std::vector<Variant> v;
  for (const auto& f : robot::kHardwareLimitFields)
    addFieldVariants(base, 0, "  " + std::string(f.key) + ": ", f, f.key, v);
  const int n = expectAllRefused(v, dir.path(), ".yaml", [](const std::string& p) { robot::readRobotLimits(p); });
  EXPECT_GE(n, 27 * 14);
}

// The study and scenario readers have no field tables: their keys are
// listed here, each with the values above (a study's numbers have ranges
// the reader states, so the corpus needs only values outside every range).
TEST(MalformedCorpusTest, StudyAndScenarioKeysRefuseMalformedValues) {
  ScratchDir dir("malformed-study");
  const std::string study =
      "name: probe\n"
      "parameters:\n"
      "  k_f: {lower: 0.03, upper: 0.12}\n"
      "  theta_b: {lower: 0.1, upper: 0.3}\n"
      "scenario:\n"
      "  duration: 3\n"
      "  window: 4\n"
      "algorithm:\n"
      "  max_evaluations: 16\n"
      "  population: 8\n"
      "  seed: 1\n"
      "stability:\n"
      "  settle: 12\n"
      "  accuracy: 1.0e-9\n"
      "basin:\n"
      "  starts: 8\n"
      "  strides: 16\n"
      "  period_max: 8\n"
      "  return_tolerance: 0.05\n"
      "  recurrence: 0.02\n"
      "  envelope_margin: 1.5\n"
      "  check_starts: 4\n"
      "acceptance:\n"
      "  duration: 20\n"
      "  basin_returned_min: 0.9\n"
      "  basin_check_returned_min: 0.8\n";
  writeFile(dir / "base.yaml", study);
  ASSERT_NO_THROW(optimize::loadStudy(dir / "base.yaml", sourceResolver()));
  std::vector<Variant> v;
  const std::vector<std::string> numeric_only = {".nan", ".inf", "abc", "[1, 2]", "{a: 1}",
                                                 "'3'", "1.0.0", "0x10", "+-0.1", "1e999", "-5"};
  for (const char* key : {"  duration: ", "  window: ", "  max_evaluations: ", "  population: ",
                          "  settle: ", "  accuracy: ", "  starts: ", "  strides: ", "  period_max: ",
                          "  return_tolerance: ", "  recurrence: ", "  envelope_margin: ",
                          "  check_starts: ", "  basin_returned_min: ", "  basin_check_returned_min: "})
    for (const std::string& val : numeric_only) {
      std::string k = key;
      k = k.substr(2, k.size() - 4);
      v.push_back({k + " = " + val, k, replaceValue(study, 0, key, val)});
    }
  const int n = expectAllRefused(v, dir.path(), ".yaml", [](const std::string& p) {
    optimize::loadStudy(p, sourceResolver());
  });
  EXPECT_GE(n, 15 * 11);
}

// The disturbance field tables (sim/disturbance.h): every number of a push
// and of a ground step, in a study's `disturbances` list, in its
// acceptance.push_recovery list and in a scenario file's `disturbances`,
// with every malformed value; and the entries' own shape (not a list, a map
// with no or two kinds, an unknown key, a trigger conflict).
TEST(MalformedCorpusTest, EveryDisturbanceFieldRefusesEveryMalformedValue) {
  ScratchDir dir("malformed-disturbance");
  const std::string head =
      "name: probe\n"
      "parameters:\n"
      "  k_f: {lower: 0.03, upper: 0.12}\n"
      "  theta_b: {lower: 0.1, upper: 0.3}\n"
      "algorithm: {max_evaluations: 16, population: 8}\n";
  // One line per field, so that each value can be replaced on its own.
  const std::string push_lines =
      "      t: 3\n      jx: 2.5\n      jz: 0.5\n      duration: 0.01\n";
  const std::string phase_lines = "      phase: mid_flight\n      after: 4\n      n: 2\n"
                                  "      jx: 2.5\n      jz: 0.5\n      duration: 0.01\n";
  const std::string step_lines = "      x: 2\n      dz: 0.02\n";
  const std::string study = head + "disturbances:\n  - push:\n" + push_lines +
                            "  - push:\n" + phase_lines + "  - ground_step:\n" + step_lines +
                            "acceptance:\n  push_recovery:\n    - recovery_hops: 8\n"
                            "      speed_tolerance: 0.1\n" + phase_lines;
  const std::string scenario = "output: out/probe\nduration: 1\ndisturbances:\n  - push:\n" +
                               push_lines + "  - ground_step:\n" + step_lines;
  writeFile(dir / "study.yaml", study);
  writeFile(dir / "scenario.yaml", scenario);
  ASSERT_NO_THROW(optimize::loadStudy(dir / "study.yaml", sourceResolver()));
  ASSERT_NO_THROW(sim::loadScenario(dir / "scenario.yaml"));
  std::vector<Variant> sv, cv;
  const std::size_t first_push = study.find("disturbances:");
  const std::size_t phase_push = study.find("  - push:\n      phase");
  const std::size_t step = study.find("  - ground_step:");
  const std::size_t recovery = study.find("push_recovery:");
  for (const auto& f : sim::kPushFields) {
    const std::string prefix = "      " + std::string(f.key) + ": ";
    if (std::string(f.key) != "after") addFieldVariants(study, first_push, prefix, f, f.key, sv);
    if (std::string(f.key) != "t") {
      addFieldVariants(study, phase_push, prefix, f, f.key, sv);
      addFieldVariants(study, recovery, prefix, f, f.key, sv);
    }
    if (std::string(f.key) != "after")
      addFieldVariants(scenario, 0, prefix, f, f.key, cv);
  }
  for (const auto& f : sim::kGroundStepFields) {
    addFieldVariants(study, step, "      " + std::string(f.key) + ": ", f, f.key, sv);
    addFieldVariants(scenario, scenario.find("ground_step"), "      " + std::string(f.key) + ": ",
                     f, f.key, cv);
  }
  // The integer n and the phase name, and the recovery's own numbers.
  for (const std::string& v : {"0", "1.5", "1001", "abc", "[1]"}) {
    sv.push_back({"n = " + v, "n", replaceValue(study, phase_push, "      n: ", v)});
    sv.push_back({"recovery_hops = " + v, "recovery_hops",
                  replaceValue(study, recovery, "    - recovery_hops: ", v == "0" ? "-1" : v)});
  }
  sv.push_back({"phase = flight", "phase", replaceValue(study, phase_push, "      phase: ", "flight")});
  sv.push_back({"speed_tolerance = 0", "speed_tolerance",
                replaceValue(study, recovery, "      speed_tolerance: ", "0")});
  // The shape of the entries.
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string t = study;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  sv.push_back({"disturbances not a list", "disturbances",
                head + "disturbances: {push: {t: 1, jx: 1}}\n"});
  sv.push_back({"an entry with two kinds", "disturbances[0]",
                head + "disturbances:\n  - {push: {t: 1, jx: 1}, ground_step: {x: 1, dz: 0.01}}\n"});
  sv.push_back({"an entry of an unknown kind", "disturbances[0]",
                head + "disturbances:\n  - {shove: {t: 1, jx: 1}}\n"});
  sv.push_back({"an unknown push key", "force", with("      t: 3\n", "      t: 3\n      force: 1\n")});
  sv.push_back({"t and phase", "disturbances[1].push",
                with("      phase: mid_flight\n", "      phase: mid_flight\n      t: 1\n")});
  sv.push_back({"no trigger", "disturbances[0].push", with("      t: 3\n", "")});
  sv.push_back({"a zero impulse", "jx", head + "disturbances:\n  - {push: {t: 1, jx: 0}}\n"});
  sv.push_back({"a missing dz", "dz", with("      dz: 0.02\n", "")});
  sv.push_back({"push_recovery not a list", "push_recovery",
                head + "acceptance:\n  push_recovery: {jx: 1}\n"});
  const int n = expectAllRefused(sv, dir.path(), ".yaml", [](const std::string& p) {
    optimize::loadStudy(p, sourceResolver());
  });
  const int m = expectAllRefused(cv, dir.path(), ".scenario.yaml",
                                 [](const std::string& p) { sim::loadScenario(p); });
  EXPECT_GE(n, (4 + 5 + 5 + 2) * 14);
  EXPECT_GE(m, (4 + 2) * 14);
}

}  // namespace
}  // namespace hoptune
