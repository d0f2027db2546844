#include "controller/fsm_params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "common/exact_number.h"

namespace hoptune::controller {
namespace {

std::string sourceDir() {
  const char* dir = std::getenv("HOPTUNE_SOURCE_DIR");
  return dir != nullptr ? dir : ".";
}

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "hoptune_fsm_params_test_" + name;
}

std::string writeText(const std::string& name, const std::string& text) {
  const std::string path = tempPath(name);
  std::ofstream(path) << text;
  return path;
}

// The what() of the ParamError thrown by `f`, or a failure.
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParamError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ParamError, got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected ParamError, nothing thrown";
  return "";
}

// The defaults as YAML with the line of `key` replaced by `line` (removed if
// `line` is empty).
std::string defaultsWithLine(const std::string& key, const std::string& line) {
  std::istringstream in(fsmParamsToYaml(FsmParams{}));
  std::string out, current;
  bool found = false;
  while (std::getline(in, current)) {
    if (current.rfind(key + ":", 0) == 0) {
      found = true;
      if (!line.empty()) out += line + "\n";
    } else {
      out += current + "\n";
    }
  }
  EXPECT_TRUE(found) << key;
  return out;
}

// Loads `text` from a file and returns the error message.
std::string loadError(const std::string& name, const std::string& text,
                      std::string* path_out = nullptr) {
  const std::string path = writeText(name, text);
  if (path_out != nullptr) *path_out = path;
  return errorOf([&] { readFsmParams(path); });
}

bool bitwiseEqual(const FsmParams& a, const FsmParams& b) {
  for (const FsmParamField& field : kFsmParamFields) {
    const double x = a.*(field.member);
    const double y = b.*(field.member);
    if (std::memcmp(&x, &y, sizeof(double)) != 0) return false;
  }
  return true;
}

// Every field moved by one ulp from its default (towards zero, or up from
// zero), so that each value needs all 17 significant digits to survive.
FsmParams oddValues() {
  FsmParams p;
  for (const FsmParamField& field : kFsmParamFields) {
    double& v = p.*(field.member);
    if (isSwitch(field)) {
      v = 1.0;  // a switch takes only 0 or 1; 1 is not its default
      continue;
    }
    v = v != 0.0 ? std::nextafter(v, 0.0) : std::nextafter(0.0, 1.0);
  }
  return p;
}

TEST(controller_fsm_params, DefaultsAreValid) { EXPECT_NO_THROW(validate(FsmParams{})); }

TEST(controller_fsm_params, BaselineStudyFileLoads) {
  const std::string path = sourceDir() + "/studies/fsm_baseline.yaml";
  FsmParams p;
  ASSERT_NO_THROW(p = readFsmParams(path));
  // Spot checks of values the brief fixes: the paper's 0.5 ms sample period,
  // Table 1 link length and the 10 mA rated servovalve current.
  EXPECT_EQ(p.sample_period, 0.0005);
  EXPECT_EQ(p.link_length, 0.18);
  EXPECT_LE(p.i1_max, 0.010);
  EXPECT_LE(p.i2_max, 0.010);
}

TEST(controller_fsm_params, EveryRecordIsSound) {
  // min ≤ max, the default in range, keys and members unique, unit and doc
  // given (common::fieldTableProblems names each problem).
  EXPECT_EQ(common::fieldTableProblems(kFsmParamFields, FsmParams{},
                                       common::formatExact),
            std::vector<std::string>{});
}

TEST(controller_fsm_params, ValidateRefusesJustOutsideEveryRange) {
  // One ulp beyond each (closed) end: the checked range is exactly the
  // record's, and the message gives the key, the value and the record's
  // range text.
  for (const FsmParamField& field : kFsmParamFields) {
    for (const double value : common::nearestOutside(field)) {
      FsmParams p;
      p.*(field.member) = value;
      const std::string message = errorOf([&] { validate(p, "src.yaml"); });
      const std::string expected =
          "src.yaml: key '" + std::string(field.key) + "' = " +
          common::formatExact(value) + " is outside the valid range " +
          common::rangeText(field, common::formatExact);
      EXPECT_EQ(message, expected);
    }
  }
}

TEST(controller_fsm_params, ReferenceRowsComeFromTheRecords) {
  const std::vector<common::ReferenceRow> rows = fsmParamsReference();
  ASSERT_EQ(rows.size(), kFsmParamFields.size());
  EXPECT_EQ(rows[0].key, "k_p");
  EXPECT_EQ(rows[0].unit, "A/rad");
  EXPECT_EQ(rows[0].range, "[0, 1]");
  EXPECT_EQ(rows[0].default_value, "0.05");
  EXPECT_EQ(rows[0].doc, kFsmParamFields[0].doc);
  const common::ReferenceRow& period = rows[18];
  EXPECT_EQ(period.key, "sample_period");
  // As the file's comments write it.
  EXPECT_EQ(period.range, "[1.0e-05, 0.01]");
  EXPECT_EQ(period.default_value, "0.0005");
}

TEST(controller_fsm_params, ReadsTheValuesWritten) {
  FsmParams p;
  p.k_p = 0.07;
  p.phi_d = -0.2;
  p.r_ret = 0.36;
  const FsmParams back = fsmParamsFromYaml(fsmParamsToYaml(p), "text");
  EXPECT_EQ(back.k_p, 0.07);
  EXPECT_EQ(back.phi_d, -0.2);
  EXPECT_EQ(back.r_ret, 0.36);
  EXPECT_EQ(back.f_s, FsmParams{}.f_s);
}

TEST(controller_fsm_params, TextRoundTripIsBitExact) {
  const FsmParams p = oddValues();
  ASSERT_NO_THROW(validate(p));
  EXPECT_TRUE(bitwiseEqual(fsmParamsFromYaml(fsmParamsToYaml(p), "text"), p));
  EXPECT_TRUE(bitwiseEqual(
      fsmParamsFromYaml(fsmParamsToYaml(FsmParams{}), "text"), FsmParams{}));
}

TEST(controller_fsm_params, FileRoundTripIsBitExact) {
  const FsmParams p = oddValues();
  const std::string path = tempPath("round_trip.yaml");
  writeFsmParams(p, path);
  EXPECT_TRUE(bitwiseEqual(readFsmParams(path), p));
}

TEST(controller_fsm_params, WrittenFileNamesUnitsAndRanges) {
  FsmParams p;
  p.k_p = 0.05;
  p.sample_period = 0.0005;
  const std::string text = fsmParamsToYaml(p);
  EXPECT_NE(text.find("k_p: 0.05  # [0, 1] A/rad"), std::string::npos) << text;
  EXPECT_NE(text.find("sample_period: 0.0005  # [1.0e-05, 0.01] s"),
            std::string::npos)
      << text;
  // Values outside the plain-notation band keep a decimal point (YAML 1.1).
  FsmParams tiny;
  tiny.bottom_min_time = 2e-7;
  EXPECT_NE(fsmParamsToYaml(tiny).find("bottom_min_time: 2.0e-07  #"),
            std::string::npos);
}

TEST(controller_fsm_params, SwitchesAcceptOnlyZeroOrOne) {
  int switches = 0;
  for (const FsmParamField& field : kFsmParamFields) {
    if (!isSwitch(field)) continue;
    ++switches;
    EXPECT_EQ(field.min, 0.0) << field.key;
    EXPECT_EQ(field.max, 1.0) << field.key;
    EXPECT_EQ(FsmParams{}.*(field.member), 0.0) << field.key;  // paper's law
    FsmParams p;
    p.*(field.member) = 1.0;
    EXPECT_NO_THROW(validate(p)) << field.key;
    p.*(field.member) = 0.5;
    try {
      validate(p, "src.yaml");
      ADD_FAILURE() << field.key << ": 0.5 accepted";
    } catch (const ParamError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(field.key), std::string::npos) << message;
      EXPECT_NE(message.find("{0, 1}"), std::string::npos) << message;
    }
    const std::string text = fsmParamsToYaml(FsmParams{});
    const std::string key = std::string(field.key) + ": 0";
    std::string bad = text;
    bad.replace(bad.find(key), key.size(), std::string(field.key) + ": 0.25");
    EXPECT_THROW(fsmParamsFromYaml(bad, "text"), ParamError) << field.key;
  }
  // touchdown_frame_world, pitch_two_sided, hold_attitude, ext_end_on_phidot
  EXPECT_EQ(switches, 4);
}

TEST(controller_fsm_params, ExtensionDefaultsAreThePapersLaws) {
  const FsmParams p;
  EXPECT_EQ(p.touchdown_frame_world, 0.0);
  EXPECT_EQ(p.k_d, 0.0);
  EXPECT_EQ(p.pitch_two_sided, 0.0);
  EXPECT_EQ(p.hold_attitude, 0.0);
  EXPECT_EQ(p.ext_end_on_phidot, 0.0);
  EXPECT_EQ(p.k_neutral, 1.0);
}

TEST(controller_fsm_params, AcceptsIntegersSignsAndComments) {
  const std::string text =
      defaultsWithLine("k_p", "k_p: 1   # an integer is a number") +
      "# a trailing comment\n";
  EXPECT_EQ(fsmParamsFromYaml(text, "text").k_p, 1.0);
  const std::string plus = defaultsWithLine("theta_b", "theta_b: +0.125");
  EXPECT_EQ(fsmParamsFromYaml(plus, "text").theta_b, 0.125);
}

TEST(controller_fsm_params, OutOfRangeNamesFileKeyValueAndRange) {
  std::string path;
  const std::string message =
      loadError("out_of_range.yaml", defaultsWithLine("k_p", "k_p: 2.5"), &path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("'k_p'"), std::string::npos) << message;
  EXPECT_NE(message.find("2.5"), std::string::npos) << message;
  EXPECT_NE(message.find("[0, 1] A/rad"), std::string::npos) << message;
}

TEST(controller_fsm_params, BelowMinimumIsRefused) {
  std::string path;
  const std::string message = loadError(
      "below_min.yaml", defaultsWithLine("f_s", "f_s: 0.25"), &path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("'f_s'"), std::string::npos) << message;
  EXPECT_NE(message.find("0.25"), std::string::npos) << message;
  EXPECT_NE(message.find("[0.5, 50] Hz"), std::string::npos) << message;
}

TEST(controller_fsm_params, NanIsRefused) {
  const std::string message =
      loadError("nan.yaml", defaultsWithLine("k_f", "k_f: nan"));
  EXPECT_NE(message.find("'k_f'"), std::string::npos) << message;
  EXPECT_NE(message.find("nan"), std::string::npos) << message;
  EXPECT_NE(message.find("[0, 1] rad/(m/s)"), std::string::npos) << message;
  // YAML's own spelling is not a plain decimal number here.
  EXPECT_NE(loadError("dotnan.yaml", defaultsWithLine("k_f", "k_f: .nan"))
                .find("'.nan'"),
            std::string::npos);
}

TEST(controller_fsm_params, UnknownKeyIsRefused) {
  std::string path;
  const std::string message = loadError(
      "unknown.yaml", fsmParamsToYaml(FsmParams{}) + "k_pp: 0.125\n", &path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find(": key 'k_pp' is unknown"), std::string::npos) << message;
  EXPECT_NE(message.find("valid keys: "), std::string::npos) << message;
  EXPECT_NE(message.find(" k_p,"), std::string::npos) << message;
}

TEST(controller_fsm_params, AngleInDegreesIsAnUnknownKey) {
  // The file is SI only; a `_deg` key is not silently converted.
  const std::string message = loadError(
      "deg.yaml", defaultsWithLine("phi_d", "phi_d_deg: -5.5"));
  EXPECT_NE(message.find("key 'phi_d_deg' is unknown"), std::string::npos)
      << message;
}

TEST(controller_fsm_params, MissingKeyIsRefused) {
  std::string path;
  const std::string message =
      loadError("missing.yaml", defaultsWithLine("r_ret", ""), &path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("key 'r_ret' is missing (valid range [0.1, 1] m)"),
            std::string::npos)
      << message;
}

TEST(controller_fsm_params, DuplicateKeyIsRefused) {
  const std::string message = loadError(
      "duplicate.yaml", fsmParamsToYaml(FsmParams{}) + "k_1: 0.5\n");
  EXPECT_NE(message.find("key 'k_1' is given twice (again at line "), std::string::npos)
      << message;
}

TEST(controller_fsm_params, WrongTypesAreRefused) {
  struct Case {
    const char* line;
    const char* shown;  // what the message says after the key
  };
  const Case cases[] = {
      {"k_2: fast", "= 'fast' is not a number (valid range [0, 1] A/rad)"},
      {"k_2: '0.05'", "= '0.05' is not a number (valid range [0, 1] A/rad)"},
      {"k_2: [0.05, 0.06]", "must be a number in [0, 1] A/rad"},
      {"k_2: {a: 1}", "must be a number in [0, 1] A/rad"},
      {"k_2:", "must be a number in [0, 1] A/rad"},
      {"k_2: true", "= 'true' is not a number (valid range [0, 1] A/rad)"},
      {"k_2: 0.05 A/rad", "= '0.05 A/rad' is not a number (valid range [0, 1] A/rad)"},
  };
  for (const Case& c : cases) {
    std::string path;
    const std::string message =
        loadError("wrong_type.yaml", defaultsWithLine("k_2", c.line), &path);
    EXPECT_NE(message.find(path), std::string::npos) << c.line << ": " << message;
    EXPECT_NE(message.find(": key 'k_2' " + std::string(c.shown)), std::string::npos)
        << c.line << ": " << message;
  }
}

TEST(controller_fsm_params, LegLengthsMustBeReachable) {
  // 0.6 m is inside the static range [0.1, 1] but beyond 3 l = 0.54 m.
  const std::string message =
      loadError("reach.yaml", defaultsWithLine("r_max", "r_max: 0.6"));
  EXPECT_NE(message.find("'r_max'"), std::string::npos) << message;
  EXPECT_NE(message.find("0.6"), std::string::npos) << message;
  EXPECT_NE(message.find("[0.18, 0.54] m"), std::string::npos) << message;
}

TEST(controller_fsm_params, CutoffMustBeBelowNyquist) {
  FsmParams p;
  p.sample_period = 0.0005;
  p.rate_cutoff_frequency = 1000.0;  // = 1/(2 T) for T = 0.5 ms
  const std::string message = errorOf([&] { validate(p, "candidate 7"); });
  EXPECT_NE(message.find("candidate 7"), std::string::npos) << message;
  EXPECT_NE(message.find("'rate_cutoff_frequency'"), std::string::npos)
      << message;
  EXPECT_NE(message.find("1000"), std::string::npos) << message;
  EXPECT_NE(message.find("Nyquist"), std::string::npos) << message;
}

TEST(controller_fsm_params, ValidateNamesTheSource) {
  FsmParams p;
  p.i2_max = 0.02;  // twice the rated servovalve current
  const std::string message = errorOf([&] { validate(p); });
  EXPECT_NE(message.find("FsmParams"), std::string::npos) << message;
  EXPECT_NE(message.find("'i2_max'"), std::string::npos) << message;
  EXPECT_NE(message.find("0.02"), std::string::npos) << message;
  EXPECT_NE(message.find("[0, 0.01] A"), std::string::npos) << message;
}

TEST(controller_fsm_params, MalformedFilesAreRefused) {
  std::string path;
  std::string message = loadError("not_a_map.yaml", "- 1\n- 2\n", &path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("the top level must be a YAML map"), std::string::npos) << message;
  message = loadError("syntax.yaml", "k_p: [0.05\n", &path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("not valid YAML"), std::string::npos) << message;
  message = loadError("empty.yaml", "", &path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  const std::string missing = tempPath("does_not_exist.yaml");
  message = errorOf([&] { readFsmParams(missing); });
  EXPECT_NE(message.find(missing), std::string::npos) << message;
}

TEST(controller_fsm_params, UnwritablePathIsReported) {
  const std::string path = tempPath("no_such_dir/params.yaml");
  const std::string message =
      errorOf([&] { writeFsmParams(FsmParams{}, path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
}

}  // namespace
}  // namespace hoptune::controller
