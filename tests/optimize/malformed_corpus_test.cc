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
      "acceptance:\n"
      "  duration: 20\n";
  writeFile(dir / "base.yaml", study);
  ASSERT_NO_THROW(optimize::loadStudy(dir / "base.yaml", sourceResolver()));
  std::vector<Variant> v;
  const std::vector<std::string> numeric_only = {".nan", ".inf", "abc", "[1, 2]", "{a: 1}",
                                                 "'3'", "1.0.0", "0x10", "+-0.1", "1e999", "-5"};
  for (const char* key : {"  duration: ", "  window: ", "  max_evaluations: ", "  population: ",
                          "  settle: ", "  accuracy: "})
    for (const std::string& val : numeric_only) {
      std::string k = key;
      k = k.substr(2, k.size() - 4);
      v.push_back({k + " = " + val, k, replaceValue(study, 0, key, val)});
    }
  const int n = expectAllRefused(v, dir.path(), ".yaml", [](const std::string& p) {
    optimize::loadStudy(p, sourceResolver());
  });
  EXPECT_GE(n, 60);
}

}  // namespace
}  // namespace hoptune
