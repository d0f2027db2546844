#include "sim/model_params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/exact_number.h"
#include "test_util.h"

namespace hoptune::sim {
namespace {

using test::sourceDir;
using test::writeTemp;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

/// Replaces the value of `section.key` in YAML text laid out as toYaml()
/// writes it (two-space indented keys under unindented section headers), or
/// removes the line when `value` is empty. Fails the test if the key is absent.
std::string withValue(const std::string& yaml, const std::string& section,
                      const std::string& key, const std::optional<std::string>& value) {
  std::ostringstream out;
  bool in_section = false, done = false;
  for (const std::string& l : lines(yaml)) {
    if (!l.empty() && l[0] != ' ') in_section = (l == section + ":");
    if (in_section && !done && l.rfind("  " + key + ":", 0) == 0) {
      done = true;
      if (value) out << "  " << key << ": " << *value << "\n";
      continue;
    }
    out << l << "\n";
  }
  EXPECT_TRUE(done) << section << "." << key << " not found in the YAML text";
  return out.str();
}

/// Inserts a line right after the header of `section`.
std::string withExtraLine(const std::string& yaml, const std::string& section,
                          const std::string& line) {
  std::ostringstream out;
  for (const std::string& l : lines(yaml)) {
    out << l << "\n";
    if (l == section + ":") out << line << "\n";
  }
  return out.str();
}

/// The message of the ModelParamError that loading `yaml` from a file raises.
/// The file is real so that the message's file name is the one loadModelParams
/// was given.
std::string loadError(const std::string& name, const std::string& yaml, std::string* path_out) {
  const std::string path = writeTemp(name, yaml);
  if (path_out != nullptr) *path_out = path;
  try {
    loadModelParams(path);
  } catch (const ModelParamError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ModelParamError, got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "loading " << name << " did not throw";
  return "";
}

/// Checks that `message` names each of `parts` (file, key, value, range).
void expectMentions(const std::string& message, const std::vector<std::string>& parts) {
  for (const std::string& p : parts)
    EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' missing from: " << message;
}

const std::string kDefaultsYaml = toYaml(ModelParams{});

TEST(ModelParamsTest, DefaultsAreValid) { EXPECT_NO_THROW(validate(ModelParams{})); }

TEST(ModelParamsTest, CommittedModelFileEqualsInCodeDefaults) {
  // Single source of truth: studies/models/kenken.yaml restates the in-code
  // defaults with citations and must not drift from them. toYaml() writes
  // every field with 17 significant digits, so equal text means bitwise equal
  // doubles; comparing line by line names the field that drifted.
  const ModelParams file = loadModelParams(sourceDir() + "/studies/models/kenken.yaml");
  const std::vector<std::string> got = lines(toYaml(file));
  const std::vector<std::string> want = lines(kDefaultsYaml);
  ASSERT_EQ(got.size(), want.size());
  std::string section;
  for (size_t i = 0; i < got.size(); ++i) {
    if (!want[i].empty() && want[i][0] != ' ') section = want[i];
    EXPECT_EQ(got[i], want[i]) << "in section " << section;
  }
}

TEST(ModelParamsTest, ToYamlParseRoundTripIsExact) {
  // Non-default values, including ones that need all 17 digits, must come
  // back bitwise.
  ModelParams p;
  p.body.mass = 10.0 / 3.0;
  p.leg.shank.com_fraction = 0.1 + 0.2;  // 0.30000000000000004
  p.hydraulics.bulk_modulus = 1.2345678901234567e9;
  p.hydraulics.internal_leakage = 3.3e-13;
  p.simulation.accuracy = 1e-7;
  const ModelParams q = parseModelParams(toYaml(p), "roundtrip");
  EXPECT_EQ(q.body.mass, p.body.mass);
  EXPECT_EQ(q.leg.shank.com_fraction, p.leg.shank.com_fraction);
  EXPECT_EQ(q.hydraulics.bulk_modulus, p.hydraulics.bulk_modulus);
  EXPECT_EQ(q.hydraulics.internal_leakage, p.hydraulics.internal_leakage);
  EXPECT_EQ(q.simulation.accuracy, p.simulation.accuracy);
  EXPECT_EQ(toYaml(q), toYaml(p));
}

TEST(ModelParamsTest, EveryRecordIsSound) {
  // Per section: min ≤ max (no empty open range), the default in range,
  // keys and members unique, unit and doc given.
  const ModelParams defaults;
  int sections = 0;
  forEachModelSection(defaults, [&](const char* section, const auto& fields, const auto& part) {
    ++sections;
    EXPECT_EQ(common::fieldTableProblems(fields, part, common::formatExactPlain),
              std::vector<std::string>{})
        << section;
  });
  EXPECT_EQ(sections, 8);
}

TEST(ModelParamsTest, ValidateRefusesJustOutsideEveryRange) {
  // At an open end the end itself, at a closed end one ulp beyond it: the
  // checked range is exactly the record's, and the message gives the key,
  // the value and the record's range text.
  const ModelParams defaults;
  forEachModelSection(defaults, [&](const char* section, const auto& fields, const auto&) {
    for (const auto& field : fields) {
      const std::string name = std::string(section) + "." + field.key;
      for (const double value : common::nearestOutside(field)) {
        ModelParams p;
        *findModelField(p, name) = value;
        try {
          validate(p, "model.yaml");
          ADD_FAILURE() << name << " = " << value << " accepted";
        } catch (const ModelParamError& e) {
          EXPECT_EQ(std::string(e.what()),
                    "model.yaml: key '" + name + "' = " + common::formatExactPlain(value) +
                        " is outside the valid range " +
                        common::rangeText(field, common::formatExactPlain));
        }
      }
    }
  });
}

TEST(ModelParamsTest, ReferenceListsEveryKeyInFileOrder) {
  // The choices first in their section, as toYaml() writes them.
  const std::vector<common::ReferenceRow> rows = modelParamsReference();
  std::vector<std::string> keys;
  for (const common::ReferenceRow& row : rows) keys.push_back(row.key);
  std::vector<std::string> want;
  std::string section;
  for (const std::string& l : lines(kDefaultsYaml)) {
    if (!l.empty() && l[0] != ' ') {
      section = l.substr(0, l.size() - 1);
    } else {
      want.push_back(section + "." + l.substr(2, l.find(':') - 2));
    }
  }
  ASSERT_EQ(keys, want);
  const common::ReferenceRow& friction = rows[28];
  EXPECT_EQ(friction.key, "contact.friction_model");
  EXPECT_EQ(friction.range, "one of: regularized, stiction");
  EXPECT_EQ(friction.default_value, "stiction");
  const common::ReferenceRow& supply = rows[36];
  EXPECT_EQ(supply.key, "hydraulics.supply_pressure");
  EXPECT_EQ(supply.unit, "Pa");
  EXPECT_EQ(supply.range, "(0, 40000000]");
  EXPECT_EQ(supply.default_value, "14000000");
}

TEST(ModelParamsTest, RejectsUnknownKeyNamingFileKeyAndValidKeys) {
  std::string path;
  const std::string msg =
      loadError("unknown_key.yaml", withExtraLine(kDefaultsYaml, "body", "  mas: 9.66"), &path);
  expectMentions(msg, {path, "key 'body.mas' is unknown", "mass", "inertia_about_hip"});
}

TEST(ModelParamsTest, RejectsUnknownSectionNamingFileAndValidSections) {
  std::string path;
  const std::string msg =
      loadError("unknown_section.yaml", kDefaultsYaml + "bodyy:\n  mass: 1\n", &path);
  expectMentions(msg, {path, "key 'bodyy' is unknown", "body", "hydraulics"});
}

TEST(ModelParamsTest, RejectsMissingKeyNamingFileKeyAndRange) {
  std::string path;
  const std::string msg =
      loadError("missing_key.yaml", withValue(kDefaultsYaml, "body", "mass", std::nullopt), &path);
  expectMentions(msg, {path, "key 'body.mass' is missing", "(0, 100] kg"});
}

TEST(ModelParamsTest, RejectsMissingSection) {
  // Removing a whole section is a missing key too; its first key (the
  // friction model's choice) is named.
  std::string yaml;
  bool skip = false;
  for (const std::string& l : lines(kDefaultsYaml)) {
    if (!l.empty() && l[0] != ' ') skip = (l == "contact:");
    if (!skip) yaml += l + "\n";
  }
  std::string path;
  const std::string msg = loadError("missing_section.yaml", yaml, &path);
  expectMentions(msg, {path, "key 'contact.friction_model' is missing", "regularized, stiction"});
}

TEST(ModelParamsTest, RejectsNegativeMassNamingFileKeyValueAndRange) {
  std::string path;
  const std::string msg =
      loadError("negative_mass.yaml", withValue(kDefaultsYaml, "body", "mass", "-2.5"), &path);
  expectMentions(msg, {path, "body.mass", "-2.5", "(0, 100] kg"});
}

TEST(ModelParamsTest, RangeBoundsAreOpenOrClosedAsDocumented) {
  // body.mass is (0, 100]: 0 is refused, anything above it accepted (as far
  // as the inertia rule allows). contact.friction is [0, 3]: both ends are
  // accepted, one ulp outside is refused.
  ModelParams p;
  p.body.mass = 0.0;
  EXPECT_THROW(validate(p), ModelParamError);
  p.body.mass = 1e-3;
  EXPECT_NO_THROW(validate(p));
  p = ModelParams{};
  p.contact.friction = 0.0;
  EXPECT_NO_THROW(validate(p));
  p.contact.friction = 3.0;
  EXPECT_NO_THROW(validate(p));
  p.contact.friction = std::nextafter(3.0, 4.0);
  EXPECT_THROW(validate(p), ModelParamError);
  p.contact.friction = -1e-300;
  EXPECT_THROW(validate(p), ModelParamError);
}

TEST(ModelParamsTest, RejectsNonFiniteValues) {
  std::string path;
  const std::string msg =
      loadError("nan.yaml", withValue(kDefaultsYaml, "contact", "stiffness", ".nan"), &path);
  expectMentions(msg, {path, "contact.stiffness", "(0, 1e+09]"});
}

TEST(ModelParamsTest, RejectsStringForNumberNamingFileKeyValueAndRange) {
  std::string path;
  const std::string msg =
      loadError("string.yaml", withValue(kDefaultsYaml, "body", "mass", "heavy"), &path);
  expectMentions(msg, {path, "body.mass", "heavy", "not a number", "(0, 100] kg"});
}

TEST(ModelParamsTest, RejectsSequenceForNumber) {
  std::string path;
  const std::string msg =
      loadError("sequence.yaml", withValue(kDefaultsYaml, "leg", "hip_min", "[1, 2]"), &path);
  expectMentions(msg, {path, "leg.hip_min", "must be a number", "[-2, 0] rad"});
}

TEST(ModelParamsTest, RejectsRodNotThinnerThanBore) {
  // rod_diameter = bore_diameter is inside rod_diameter's own range [0, 0.2)
  // but leaves no annulus: the cross-field rule must catch it.
  ModelParams p;
  p.hydraulics.rod_diameter = p.hydraulics.bore_diameter;
  std::string path;
  const std::string msg = loadError("rod.yaml", toYaml(p), &path);
  expectMentions(msg, {path, "hydraulics.rod_diameter", "hydraulics.bore_diameter", "0.014145"});
  p.hydraulics.rod_diameter = std::nextafter(p.hydraulics.bore_diameter, 0.0);
  EXPECT_NO_THROW(validate(p));
}

TEST(ModelParamsTest, RejectsReliefNotAboveSupply) {
  // A relief valve that cracks at or below the supply pressure would bleed
  // the supply: relief = supply is refused.
  ModelParams p;
  p.hydraulics.relief_pressure = p.hydraulics.supply_pressure;
  std::string path;
  const std::string msg = loadError("relief.yaml", toYaml(p), &path);
  expectMentions(msg,
                 {path, "hydraulics.relief_pressure", "hydraulics.supply_pressure", "14000000"});
  p.hydraulics.relief_pressure = 12e6;
  EXPECT_THROW(validate(p), ModelParamError);
}

TEST(ModelParamsTest, RejectsOtherCrossFieldRules) {
  ModelParams p;
  p.leg.knee_min = p.leg.knee_max;
  EXPECT_THROW(validate(p), ModelParamError);
  p = ModelParams{};
  p.hydraulics.vapour_pressure = p.hydraulics.tank_pressure;
  EXPECT_THROW(validate(p), ModelParamError);
  p = ModelParams{};
  // Hip travel 1.745 rad × 0.06 m + 2 × 5 mm = 0.115 m just fits the stroke.
  p.hydraulics.stroke = 0.10;
  EXPECT_THROW(validate(p), ModelParamError);
  p = ModelParams{};
  // Body inertia about the hip below m·|c|² would need a negative central inertia.
  p.body.inertia_about_hip = 0.9 * p.body.mass * p.body.com_x * p.body.com_x;
  EXPECT_THROW(validate(p), ModelParamError);
}

TEST(ModelParamsTest, ValidateNamesItsOrigin) {
  ModelParams p;
  p.contact.friction = 4.0;
  try {
    validate(p, "my_origin.yaml");
    FAIL() << "validate accepted friction 4";
  } catch (const ModelParamError& e) {
    expectMentions(e.what(), {"my_origin.yaml", "contact.friction", "4", "[0, 3]"});
  }
}

TEST(ModelParamsTest, MissingFileIsNamed) {
  const std::string path = test::tempPath("does_not_exist.yaml");
  try {
    loadModelParams(path);
    FAIL() << "loading a missing file did not throw";
  } catch (const ModelParamError& e) {
    expectMentions(e.what(), {path});
  }
}

TEST(ModelParamsTest, ModelHashTracksValues) {
  const ModelParams a;
  ModelParams b;
  EXPECT_EQ(modelHash(a), modelHash(b));
  EXPECT_EQ(modelHash(a).size(), 16u);
  b.contact.friction = std::nextafter(b.contact.friction, 1.0);  // one ulp
  EXPECT_NE(modelHash(a), modelHash(b));
  ModelParams c;
  c.simulation.accuracy = 1e-5;
  EXPECT_NE(modelHash(a), modelHash(c));
  EXPECT_NE(modelHash(b), modelHash(c));
}

}  // namespace
}  // namespace hoptune::sim
