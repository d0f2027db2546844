// The input rules of common/yaml_reader.h hold for every kind of input file
// (issues #18 item 10, #19): model, FSM parameters, scenario, study and
// hardware file each refuse a duplicate key, a quoted number, `+-0.1`,
// `0x10`, a second document, a key that is not a plain string, NaN and an
// unknown key, with a message that names the file and the key. Also: the
// parameter files are read through the size-capped reader (/dev/zero is
// refused at once), and no model field accepts NaN, ±inf or a sampling
// interval that would make a run hang. Nothing here simulates.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/exact_number.h"
#include "controller/fsm_params.h"
#include "optimize/study.h"
#include "robot/hardware_params.h"
#include "sim/model_params.h"
#include "sim/scenario.h"
#include "study_test_support.h"

namespace hoptune {
namespace {

using optimize::testing::readFile;
using optimize::testing::ScratchDir;
using optimize::testing::sourceResolver;
using optimize::testing::writeFile;

/// `text` with the line that starts with `prefix` changed: the value after
/// the prefix (up to the first ',' or ' ', or the end of the line) set to
/// `value`, and `extra` (lines of the same map, unindented) inserted after
/// it with `indent`.
std::string edit(const std::string& text, const std::string& prefix, const std::string& value,
                 const std::string& extra, const std::string& indent) {
  std::size_t at = 0;
  if (text.compare(0, prefix.size(), prefix) != 0) {
    at = text.find("\n" + prefix);
    if (at == std::string::npos) throw std::runtime_error("no line " + prefix);
    ++at;
  }
  const std::size_t value_at = at + prefix.size();
  const std::size_t end = text.find('\n', value_at);
  const std::size_t value_end = std::min(text.find_first_of(", ", value_at), end);
  std::string lines;
  std::size_t p = 0;
  while (p < extra.size()) {
    const std::size_t q = extra.find('\n', p);
    lines += indent + extra.substr(p, q - p) + "\n";
    p = q == std::string::npos ? extra.size() : q + 1;
  }
  return text.substr(0, value_at) + value + text.substr(value_end, end + 1 - value_end) + lines +
         text.substr(end + 1);
}

/// One kind of input file: a valid text, one number of it whose range holds
/// -0.1 and 0 (its line's prefix, its key path and its leaf line), and its
/// parser.
struct Kind {
  std::string name;
  std::string source;  ///< What every message must name.
  std::string map;     ///< Key path of the map that holds the number ("" = top level).
  std::string key;     ///< Key path of the number.
  /// The file text with the number set to `value`, `extra` lines in its map
  /// and `trailer` at the end.
  std::function<std::string(const std::string& value, const std::string& extra,
                            const std::string& trailer)>
      text;
  std::string value;                                   ///< The number's valid text.
  std::function<std::string(const std::string&)> line;  ///< The number's line with another value.
  std::function<void(const std::string&)> parse;        ///< Throws on a refused text.
};

std::string sourceDir() { return optimize::testing::sourceDir(); }

Kind modelKind() {
  const std::string base = sim::toYaml(sim::ModelParams{});
  return {"model", "model.yaml", "body", "body.com_x",
          [base](const std::string& v, const std::string& x, const std::string& t) {
            return edit(base, "  com_x: ", v, x, "  ") + t;
          },
          common::formatExactPlain(sim::ModelParams{}.body.com_x),
          [](const std::string& v) { return "com_x: " + v; },
          [](const std::string& text) { sim::parseModelParams(text, "model.yaml"); }};
}

Kind fsmKind() {
  const std::string base = controller::fsmParamsToYaml(controller::FsmParams{});
  return {"fsm", "fsm.yaml", "", "phi_d",
          [base](const std::string& v, const std::string& x, const std::string& t) {
            return edit(base, "phi_d: ", v, x, "") + t;
          },
          common::formatExact(controller::FsmParams{}.phi_d),
          [](const std::string& v) { return "phi_d: " + v; },
          [](const std::string& text) { controller::fsmParamsFromYaml(text, "fsm.yaml"); }};
}

Kind scenarioKind(const std::string& path) {
  const std::string base =
      "output: out\nduration: 1\ninitial:\n  kind: drop\n  forward_speed: 0.1\n";
  return {"scenario", path, "initial", "initial.forward_speed",
          [base](const std::string& v, const std::string& x, const std::string& t) {
            return edit(base, "  forward_speed: ", v, x, "  ") + t;
          },
          "0.1", [](const std::string& v) { return "forward_speed: " + v; },
          [path](const std::string& text) {
            writeFile(path, text);
            sim::loadScenario(path);
          }};
}

Kind studyKind() {
  const std::string base =
      "name: probe\nparameters:\n  k_f: {lower: 0.03, upper: 0.12}\n"
      "  theta_b: {lower: 0.1, upper: 0.3}\nconstraints:\n  pitch_min: -1\n";
  return {"study", "study.yaml", "constraints", "constraints.pitch_min",
          [base](const std::string& v, const std::string& x, const std::string& t) {
            return edit(base, "  pitch_min: ", v, x, "  ") + t;
          },
          "-1", [](const std::string& v) { return "pitch_min: " + v; },
          [](const std::string& text) { optimize::parseStudy(text, "study.yaml", sourceResolver()); }};
}

robot::HardwareParams baselineHardware() {
  robot::HardwareParams hw;
  hw.model_file = "studies/models/kenken.yaml";
  hw.model_hash = "0123456789abcdef";
  hw.source_study = "tests";
  hw.git_revision = "test-revision";
  hw.limits.current_max = 0.010;
  hw.limits.hip_min = -1.2217;
  hw.limits.hip_max = 0.5236;
  hw.limits.knee_min = -2.1049;
  hw.limits.knee_max = -0.5794;
  hw.limits.ankle_min = -2.618;
  hw.limits.ankle_max = -0.0873;
  hw.limits.leg_length_min = 0.18 * std::sqrt(5.0 + 4.0 * std::cos(hw.limits.knee_min));
  hw.limits.leg_length_max = 0.18 * std::sqrt(5.0 + 4.0 * std::cos(hw.limits.knee_max));
  hw.params = controller::readFsmParams(sourceDir() + "/studies/fsm_baseline.yaml");
  return hw;
}

// The hardware file's text with its checksum line made anew, so that the
// checksum is never what refuses an edited file.
Kind hardwareKind() {
  const robot::HardwareParams hw = baselineHardware();
  const std::string full = robot::hardwareParamsToText(hw);
  const std::string base = full.substr(0, full.rfind("checksum: "));
  // The rest of the phi_d line after its value: ", unit: "rad"}".
  const std::size_t line = base.find("\n  phi_d: {value: ") + 1;
  const std::size_t comma = base.find(',', line);
  const std::string unit = base.substr(comma, base.find('\n', line) - comma);
  return {"hardware", "hw.yaml", "params", "params.phi_d",
          [base](const std::string& v, const std::string& x, const std::string& t) {
            const std::string body = edit(base, "  phi_d: {value: ", v, x, "  ") + t;
            return body + "checksum: \"" + robot::hardwareChecksum(body) + "\"\n";
          },
          common::formatExact(hw.params.phi_d),
          [unit](const std::string& v) { return "phi_d: {value: " + v + unit; },
          [](const std::string& text) { robot::hardwareParamsFromText(text, "hw.yaml"); }};
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::bad_alloc&) {
    return "<bad_alloc>";
  } catch (const std::exception& e) {
    return e.what();
  }
  return "<no exception>";
}

class InputRulesTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    const std::string& k = GetParam();
    if (k == "model") kind_ = modelKind();
    if (k == "fsm") kind_ = fsmKind();
    if (k == "scenario") kind_ = scenarioKind(dir_.path() + "/scenario.yaml");
    if (k == "study") kind_ = studyKind();
    if (k == "hardware") kind_ = hardwareKind();
  }
  std::string text(const std::string& value, const std::string& extra = "",
                   const std::string& trailer = "") const {
    return kind_.text(value, extra, trailer);
  }
  /// The message of parsing `text`, which must be refused.
  std::string refusal(const std::string& text) const {
    return messageOf([&] { kind_.parse(text); });
  }
  std::string full(const std::string& key) const {
    return kind_.map.empty() ? key : kind_.map + "." + key;
  }
  void expectRefusedNaming(const std::string& text, const std::string& named) const {
    const std::string m = refusal(text);
    EXPECT_NE(m, "<no exception>") << text;
    EXPECT_NE(m.find(kind_.source + ": "), std::string::npos) << m;
    EXPECT_NE(m.find(named), std::string::npos) << "'" << named << "' not in: " << m;
  }
  ScratchDir dir_{"input-rules"};
  Kind kind_;
};

TEST_P(InputRulesTest, TheBaseTextIsValid) {
  // Each refusal below changes one thing of this text.
  EXPECT_EQ(refusal(text(kind_.value)), "<no exception>");
}

TEST_P(InputRulesTest, RefusesADuplicateKey) {
  expectRefusedNaming(text(kind_.value, kind_.line(kind_.value)), "'" + kind_.key + "'");
}

TEST_P(InputRulesTest, RefusesAQuotedNumber) {
  expectRefusedNaming(text("'" + kind_.value + "'"), "'" + kind_.key + "'");
}

// Each kind's number may be -0.1 and 0, so only the grammar refuses these.
TEST_P(InputRulesTest, RefusesTwoSigns) {
  EXPECT_EQ(refusal(text("-0.1")), "<no exception>");
  expectRefusedNaming(text("+-0.1"), "'" + kind_.key + "'");
}

TEST_P(InputRulesTest, RefusesAHexNumber) {
  EXPECT_EQ(refusal(text("0")), "<no exception>");
  expectRefusedNaming(text("0x10"), "'" + kind_.key + "'");
  expectRefusedNaming(text("0x0"), "'" + kind_.key + "'");
}

TEST_P(InputRulesTest, RefusesNaN) {
  expectRefusedNaming(text(".nan"), "'" + kind_.key + "'");
  expectRefusedNaming(text("nan"), "'" + kind_.key + "'");
}

TEST_P(InputRulesTest, RefusesASecondDocument) {
  expectRefusedNaming(text(kind_.value, "", "---\nextra: 1\n"), "YAML documents");
}

TEST_P(InputRulesTest, RefusesASequenceAsKey) {
  expectRefusedNaming(text(kind_.value, "[1, 2]: 3"), "[1, 2]");
}

TEST_P(InputRulesTest, RefusesAMapAsKey) {
  expectRefusedNaming(text(kind_.value, "? {a: 1}\n: 3"), "{a: 1}");
}

TEST_P(InputRulesTest, RefusesAnUnknownKey) {
  expectRefusedNaming(text(kind_.value, "no_such_key: 1"), "'" + full("no_such_key") + "'");
}

INSTANTIATE_TEST_SUITE_P(EveryKind, InputRulesTest,
                         ::testing::Values("model", "fsm", "scenario", "study", "hardware"),
                         [](const auto& info) { return info.param; });

// /dev/zero never ends: read whole it took 22 s and then threw bad_alloc.
// The size-capped reader refuses it before reading a byte.
TEST(InputFilesTest, ParameterFilesThatAreNotRegularFilesAreRefused) {
  const std::string fsm = messageOf([] { controller::readFsmParams("/dev/zero"); });
  EXPECT_NE(fsm.find("/dev/zero: is not a regular file"), std::string::npos) << fsm;
  EXPECT_THROW(controller::readFsmParams("/dev/zero"), controller::ParamError);
  const std::string hw = messageOf([] { robot::readHardwareParams("/dev/zero"); });
  EXPECT_NE(hw.find("/dev/zero: is not a regular file"), std::string::npos) << hw;
  EXPECT_THROW(robot::readHardwareParams("/dev/zero"), robot::HardwareFileError);
}

// A sampling interval far below the committed models' makes a run take
// forever (1e-300 s output samples; a 1 ns controller); the ranges stop it.
TEST(InputFilesTest, ModelSamplingIntervalsThatWouldHangARunAreRefused) {
  const std::string base = sim::toYaml(sim::ModelParams{});
  for (const auto& [prefix, value, key] :
       std::vector<std::array<std::string, 3>>{{"  output_interval: ", "1e-300", "simulation.output_interval"},
                                               {"  control_period: ", "1e-9", "simulation.control_period"}}) {
    const std::string m =
        messageOf([&] { sim::parseModelParams(edit(base, prefix, value, "", ""), "model.yaml"); });
    EXPECT_NE(m.find("model.yaml: key '" + key + "' = " + value + " is outside the valid range"),
              std::string::npos)
        << m;
  }
}

// NaN and ±inf are refused for every number of the model file and the FSM
// parameter file.
TEST(InputFilesTest, NoFieldAcceptsNaNOrInfinity) {
  const std::string model = sim::toYaml(sim::ModelParams{});
  for (const std::string& name : sim::modelFieldNames()) {
    const std::string leaf = name.substr(name.find('.') + 1);
    const std::string section = name.substr(0, name.find('.'));
    // The section's line, then its field's line.
    const std::size_t at = model.find("\n" + section + ":\n");
    const std::size_t line = model.find("\n  " + leaf + ": ", at == std::string::npos ? 0 : at);
    ASSERT_NE(line, std::string::npos) << name;
    for (const char* v : {".nan", ".inf", "-.inf"}) {
      const std::size_t value_at = line + 5 + leaf.size();  // "\n  " leaf ": "
      const std::size_t value_end = model.find_first_of(" \n", value_at);
      const std::string text = model.substr(0, value_at) + v + model.substr(value_end);
      const std::string m = messageOf([&] { sim::parseModelParams(text, "model.yaml"); });
      EXPECT_NE(m.find("model.yaml: key '" + name + "'"), std::string::npos) << v << ": " << m;
    }
  }
  const std::string fsm = controller::fsmParamsToYaml(controller::FsmParams{});
  for (const auto& field : controller::kFsmParamFields) {
    for (const char* v : {".nan", ".inf", "-.inf"}) {
      const std::string text = edit(fsm, std::string(field.key) + ": ", v, "", "");
      const std::string m = messageOf([&] { controller::fsmParamsFromYaml(text, "fsm.yaml"); });
      EXPECT_NE(m.find("fsm.yaml: key '" + std::string(field.key) + "'"), std::string::npos)
          << v << ": " << m;
    }
  }
}

}  // namespace
}  // namespace hoptune
