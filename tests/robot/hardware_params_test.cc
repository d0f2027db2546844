// The hardware parameter file: exact round trip, every refusal (tampered
// checksum, wrong schema version, missing field, out-of-limit gain, and the
// rest), and a seeded fuzz of the loader.
#include "robot/hardware_params.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hardware_test_data.h"

namespace hoptune::robot {
namespace {

using test::baselineHardware;
using test::reseal;

std::string refusal(const std::string& text) {
  try {
    hardwareParamsFromText(text, "hw.yaml");
  } catch (const HardwareFileError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected HardwareFileError, got " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected a refusal, the file was accepted";
  return "";
}

void expectContains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

// `text` with the line starting with `prefix` replaced (removed if empty).
std::string replaceLine(const std::string& text, const std::string& prefix,
                        const std::string& line) {
  std::istringstream in(text);
  std::string out, current;
  bool found = false;
  while (std::getline(in, current)) {
    if (!found && current.rfind(prefix, 0) == 0) {
      found = true;
      if (!line.empty()) out += line + "\n";
    } else {
      out += current + "\n";
    }
  }
  EXPECT_TRUE(found) << prefix;
  return out;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(robot_hardware_params, ExportAndLoadRoundTripExactly) {
  HardwareParams hw = baselineHardware();
  // Values with long decimal expansions must come back bit for bit.
  hw.params.k_d = 0.1 / 3.0 * 0.01;
  hw.params.theta_b = 0.18773000000000001;
  hw.source_study = "study \"quoted\" \\ name";
  const std::string text = hardwareParamsToText(hw);
  const HardwareParams back = hardwareParamsFromText(text, "hw.yaml");
  EXPECT_EQ(back.schema_version, kHardwareSchemaVersion);
  EXPECT_EQ(back.robot_model, "kenken");
  EXPECT_EQ(back.model_file, hw.model_file);
  EXPECT_EQ(back.model_hash, hw.model_hash);
  EXPECT_EQ(back.source_study, hw.source_study);
  EXPECT_EQ(back.git_revision, hw.git_revision);
  for (const controller::FsmParamField& f : controller::kFsmParamFields) {
    EXPECT_TRUE(sameBits(back.params.*(f.member), hw.params.*(f.member))) << f.key;
  }
  for (const HardwareLimitField& f : kHardwareLimitFields) {
    EXPECT_TRUE(sameBits(back.limits.*(f.member), hw.limits.*(f.member))) << f.key;
  }
  EXPECT_EQ(hardwareParamsToText(back), text);  // and the text is stable
}

TEST(robot_hardware_params, FileCarriesUnitsProvenanceAndChecksum) {
  const std::string text = hardwareParamsToText(baselineHardware());
  expectContains(text, "schema_version: 1\n");
  expectContains(text, "robot_model: \"kenken\"\n");
  expectContains(text, "model_hash: \"0123456789abcdef\"\n");
  expectContains(text, "git_revision: \"test-revision\"\n");
  expectContains(text, "  k_d: {value: 0.00055, unit: \"A/(rad/s)\"}\n");
  expectContains(text, "  current_max: {value: 0.01, unit: \"A\"}\n");
  for (const controller::FsmParamField& f : controller::kFsmParamFields) {
    expectContains(text, std::string("  ") + f.key + ": {value: ");
  }
  const std::size_t at = text.rfind("checksum: \"fnv1a64:");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(text.substr(at), "checksum: \"" + hardwareChecksum(text.substr(0, at)) + "\"\n");
  EXPECT_EQ(at + 37, text.size());  // 16 hex digits, the last line
}

TEST(robot_hardware_params, RefusesATamperedChecksumOrContent) {
  const std::string text = hardwareParamsToText(baselineHardware());
  // A value changed by hand, checksum left alone.
  std::string edited = replaceLine(text, "  k_1:", "  k_1: {value: 0.06, unit: \"A/rad\"}");
  std::string e = refusal(edited);
  expectContains(e, "hw.yaml: key 'checksum'");
  expectContains(e, "does not match the content");
  // Even a comment counts.
  e = refusal("# note\n" + text);
  expectContains(e, "key 'checksum'");
  // The checksum itself altered.
  std::string tampered = text;
  tampered[tampered.size() - 3] = tampered[tampered.size() - 3] == '0' ? '1' : '0';
  expectContains(refusal(tampered), "key 'checksum'");
  // Removed, or not on the last line.
  expectContains(refusal(replaceLine(text, "checksum:", "")), "key 'checksum' is missing");
  expectContains(refusal(text + "extra: 1\n"), "key 'checksum' is missing");
  // Truncated.
  expectContains(refusal(text.substr(0, text.size() / 2)), "hw.yaml");
}

TEST(robot_hardware_params, RefusesAWrongSchemaVersion) {
  const std::string text = hardwareParamsToText(baselineHardware());
  // Checked before the checksum, which belongs to the schema: a resealed
  // file of another version is still refused, and so is an unsealed one.
  std::string e = refusal(reseal(replaceLine(text, "schema_version:", "schema_version: 0")));
  expectContains(e, "key 'schema_version' = 0");
  expectContains(e, "stale file: export the parameters again");
  e = refusal(replaceLine(text, "schema_version:", "schema_version: 2"));
  expectContains(e, "file from a newer hoptune");
  e = refusal(reseal(replaceLine(text, "schema_version:", "schema_version: \"one\"")));
  expectContains(e, "key 'schema_version' = 'one' is not a number");
  e = refusal(reseal(replaceLine(text, "schema_version:", "")));
  expectContains(e, "key 'schema_version' is missing");
}

TEST(robot_hardware_params, RefusesAMissingField) {
  const std::string text = hardwareParamsToText(baselineHardware());
  std::string e = refusal(reseal(replaceLine(text, "  k_d:", "")));
  expectContains(e, "key 'params.k_d' is missing (expected {value: <number>, unit: \"A/(rad/s)\"})");
  e = refusal(reseal(replaceLine(text, "  joint_margin:", "")));
  expectContains(e, "key 'limits.joint_margin' is missing");
  e = refusal(reseal(replaceLine(text, "git_revision:", "")));
  expectContains(e, "key 'git_revision' is missing");
  e = refusal(reseal(replaceLine(text, "  k_d:", "  k_d: {unit: \"A/(rad/s)\"}")));
  expectContains(e, "key 'params.k_d.value' is missing");
}

TEST(robot_hardware_params, RefusesAnOutOfLimitGain) {
  const std::string text = hardwareParamsToText(baselineHardware());
  // 0.9 A/rad is inside the FSM's own range [0, 1] but beyond the 0.5 A/rad
  // hardware bound; the file is resealed, so only the limit check can catch it.
  const std::string e =
      refusal(reseal(replaceLine(text, "  k_1:", "  k_1: {value: 0.9, unit: \"A/rad\"}")));
  expectContains(e, "hw.yaml: field 'k_1': value 0.9 is outside the hardware range [0, 0.5] A/rad");
  expectContains(e, "position_gain_max");
  // Nor can the writer produce such a file.
  HardwareParams hw = baselineHardware();
  hw.params.k_1 = 0.9;
  EXPECT_THROW(hardwareParamsToText(hw), HardwareFileError);
}

TEST(robot_hardware_params, RefusesOtherInconsistencies) {
  const std::string text = hardwareParamsToText(baselineHardware());
  expectContains(
      refusal(reseal(replaceLine(text, "  k_1:", "  k_1: {value: 0.05, unit: \"A/deg\"}"))),
      "key 'params.k_1.unit' = 'A/deg', expected 'A/rad'");
  expectContains(
      refusal(reseal(replaceLine(text, "  k_1:", "  k_1: {value: \"0.05\", unit: \"A/rad\"}"))),
      "key 'params.k_1' = '0.05' is not a number (valid range [0, 1] A/rad)");
  expectContains(
      refusal(reseal(replaceLine(text, "  k_1:", "  k_one: {value: 0.05, unit: \"A/rad\"}"))),
      "key 'params.k_one' is unknown");
  expectContains(refusal(reseal(replaceLine(text, "robot_model:", "robot_model: \"other\""))),
                 "this controller is for 'kenken'");
  expectContains(refusal(reseal(replaceLine(text, "  current_max:",
                                            "  current_max: {value: 0.02, unit: \"A\"}\n"
                                            "  current_max: {value: 0.01, unit: \"A\"}"))),
                 "key 'limits.current_max' is given twice");
  expectContains(refusal("[1, 2]\n"), "hw.yaml: the top level must be a YAML map");
  expectContains(refusal(reseal("schema_version: 1\nparams: [\n")), "not valid YAML");
}

TEST(robot_hardware_params, WriterRefusesBadMetadata) {
  HardwareParams hw = baselineHardware();
  hw.git_revision = "";
  EXPECT_THROW(hardwareParamsToText(hw), HardwareFileError);
  hw = baselineHardware();
  hw.model_file = "a\nb";
  EXPECT_THROW(hardwareParamsToText(hw), HardwareFileError);
}

TEST(robot_hardware_params, ReadsAFileAndNamesAMissingOne) {
  const std::string path = ::testing::TempDir() + "hoptune_hw_test_" + std::to_string(::getpid());
  std::ofstream(path) << hardwareParamsToText(baselineHardware());
  EXPECT_EQ(readHardwareParams(path).params.k_2, baselineHardware().params.k_2);
  std::remove(path.c_str());
  try {
    readHardwareParams(path);
    FAIL() << "a missing file was accepted";
  } catch (const HardwareFileError& e) {
    expectContains(e.what(), path);
  }
}

// Seeded fuzz of the loader: random edits of a valid file, half of them
// resealed. The loader must never crash or throw anything but
// HardwareFileError, must refuse every changed file that was not resealed,
// and whatever it accepts must pass validateForHardware().
TEST(robot_hardware_params, FuzzedFilesAreRefusedCleanly) {
  const std::string original = hardwareParamsToText(baselineHardware());
  std::mt19937_64 rng(20240606);  // fixed seed
  auto uniform = [&](std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  int accepted = 0, refused = 0;
  for (int iteration = 0; iteration < 1500; ++iteration) {
    std::string text = original;
    const int edits = 1 + static_cast<int>(uniform(3));
    for (int k = 0; k < edits && !text.empty(); ++k) {
      switch (uniform(6)) {
        case 0:  // overwrite a byte with any byte
          text[uniform(text.size())] = static_cast<char>(uniform(256));
          break;
        case 1:  // overwrite a byte with a YAML-significant one
          text[uniform(text.size())] = ":{}[]\"'#,-.0123456789e \n"[uniform(25)];
          break;
        case 2: {  // delete a span
          const std::size_t at = uniform(text.size());
          text.erase(at, 1 + uniform(20));
          break;
        }
        case 3:  // truncate
          text.resize(uniform(text.size()));
          break;
        case 4: {  // duplicate a line
          const std::size_t at = text.find('\n', uniform(text.size()));
          const std::size_t end =
              at == std::string::npos ? std::string::npos : text.find('\n', at + 1);
          if (end != std::string::npos) text.insert(at + 1, text.substr(at + 1, end - at));
          break;
        }
        default: {  // delete a line
          const std::size_t at = text.find('\n', uniform(text.size()));
          if (at != std::string::npos) text.erase(at, text.find('\n', at + 1) - at);
          break;
        }
      }
    }
    const bool resealed = uniform(2) == 0;
    if (resealed) text = reseal(text);
    const bool unchanged = text == original || text + "\n" == original;
    try {
      const HardwareParams hw = hardwareParamsFromText(text, "fuzz.yaml");
      ++accepted;
      EXPECT_TRUE(resealed || unchanged) << "an edited, unsealed file was accepted:\n" << text;
      EXPECT_NO_THROW(validateForHardware(hw.params, hw.limits, "fuzz"));
    } catch (const HardwareFileError&) {
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "unexpected exception: " << e.what() << "\n" << text;
    }
  }
  EXPECT_GT(refused, 1000);  // nearly every edit is caught
  EXPECT_GT(accepted, 0);    // and edits that keep a valid file do load
}

}  // namespace
}  // namespace hoptune::robot
