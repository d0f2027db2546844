// hoptune export as a library: from a parameter file or a study folder to a
// hardware parameter file; refusals leave no file and an existing one
// untouched.
#include "sim/hardware_export.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "controller/fsm_params.h"
#include "test_util.h"

namespace hoptune::sim {
namespace {

namespace fs = std::filesystem;
using test::sourceDir;
using test::tempPath;

std::string inTree(const std::string& relative) { return sourceDir() + "/" + relative; }

ExportRequest fromParams(const std::string& params) {
  ExportRequest r;
  r.params_file = params;
  r.git_revision = "rev-under-test";
  r.resolve = [](const std::string& p) { return fs::path(p).is_absolute() ? p : inTree(p); };
  return r;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A study folder with best_params.yaml (the baseline, optionally edited) and,
// unless `info` is empty, study_info.json.
std::string makeStudy(const std::string& name, const std::string& info,
                      const std::string& params_text) {
  const std::string dir = tempPath(name);
  fs::create_directories(dir);
  std::ofstream(dir + "/best_params.yaml") << params_text;
  if (!info.empty()) std::ofstream(dir + "/study_info.json") << info;
  return dir;
}

std::string baselineText() { return readText(inTree("studies/fsm_baseline.yaml")); }

std::string modelHashOfTree() { return modelHash(loadModelParams(inTree(kDefaultModelFile))); }

template <typename Error>
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "unexpected exception type: " << e.what();
    return "";
  }
  ADD_FAILURE() << "nothing thrown";
  return "";
}

TEST(HardwareExportTest, ParameterFileExportsAndLoadsBack) {
  const std::string out = tempPath("hw_from_params.yaml");
  const robot::HardwareParams written =
      exportHardwareParams(fromParams("studies/fsm_baseline.yaml"), out);
  const robot::HardwareParams hw = robot::readHardwareParams(out);
  const controller::FsmParams p = controller::readFsmParams(inTree("studies/fsm_baseline.yaml"));
  for (const controller::FsmParamField& f : controller::kFsmParamFields) {
    EXPECT_TRUE(sameBits(hw.params.*(f.member), p.*(f.member))) << f.key;
  }
  EXPECT_EQ(hw.model_file, kDefaultModelFile);
  EXPECT_EQ(hw.model_hash, modelHashOfTree());
  EXPECT_EQ(hw.source_study, "studies/fsm_baseline.yaml");
  EXPECT_EQ(hw.git_revision, "rev-under-test");
  // Limits from the model file.
  const ModelParams model = loadModelParams(inTree(kDefaultModelFile));
  EXPECT_EQ(hw.limits.current_max, model.hydraulics.rated_current);
  EXPECT_EQ(hw.limits.hip_min, model.leg.hip_min);
  EXPECT_EQ(hw.limits.ankle_max, model.leg.ankle_max);
  EXPECT_NEAR(hw.limits.leg_length_min, 0.31, 1e-3);  // Table 1: 0.31–0.52 m
  EXPECT_NEAR(hw.limits.leg_length_max, 0.52, 1e-3);
  EXPECT_EQ(readText(out), robot::hardwareParamsToText(written));
  std::remove(out.c_str());
}

TEST(HardwareExportTest, SpeedOverrideIsExported) {
  ExportRequest r = fromParams("studies/fsm_baseline.yaml");
  r.speed = 0.5;
  EXPECT_EQ(prepareExport(r).params.xdot_d, 0.5);
}

TEST(HardwareExportTest, StudyFolderWithStudyInfo) {
  const std::string info =
      "{\"study\": \"cmaes_1mps\", \"git_revision\": \"abc123\", "
      "\"model_file\": \"" +
      std::string(kDefaultModelFile) + "\", \"model_hash\": \"" + modelHashOfTree() +
      "\", \"extra\": 1}";
  ExportRequest r = fromParams("");
  r.params_file.clear();
  r.study_dir = makeStudy("study_ok", info, baselineText());
  const robot::HardwareParams hw = prepareExport(r);
  EXPECT_EQ(hw.source_study, "cmaes_1mps");
  EXPECT_EQ(hw.git_revision, "abc123");
  EXPECT_EQ(hw.model_hash, modelHashOfTree());
  fs::remove_all(r.study_dir);
}

TEST(HardwareExportTest, StudyTunedOnAnotherModelIsRefused) {
  const std::string info = "{\"study\": \"old\", \"git_revision\": \"abc\", \"model_file\": \"" +
                           std::string(kDefaultModelFile) + "\", \"model_hash\": \"00000000\"}";
  ExportRequest r = fromParams("");
  r.params_file.clear();
  r.study_dir = makeStudy("study_stale", info, baselineText());
  const std::string out = tempPath("hw_stale.yaml");
  const std::string e = errorOf<ExportError>([&] { exportHardwareParams(r, out); });
  EXPECT_NE(e.find("key 'model_hash'"), std::string::npos) << e;
  EXPECT_NE(e.find("00000000"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(r.study_dir);
}

TEST(HardwareExportTest, StudyWithoutStudyInfoNeedsTheModel) {
  ExportRequest r = fromParams("");
  r.params_file.clear();
  r.study_dir = makeStudy("study_noinfo", "", baselineText());
  const std::string e = errorOf<ExportError>([&] { prepareExport(r); });
  EXPECT_NE(e.find("study_info.json: missing"), std::string::npos) << e;
  EXPECT_NE(e.find("--model"), std::string::npos) << e;
  r.model_file = kDefaultModelFile;
  const robot::HardwareParams hw = prepareExport(r);
  EXPECT_EQ(hw.source_study, fs::path(r.study_dir).filename().string());
  EXPECT_EQ(hw.git_revision, "rev-under-test");
  fs::remove_all(r.study_dir);
}

TEST(HardwareExportTest, StudyInfoWithoutAKeyIsRefused) {
  ExportRequest r = fromParams("");
  r.params_file.clear();
  r.study_dir =
      makeStudy("study_badinfo", "{\"study\": \"x\", \"git_revision\": \"y\"}", baselineText());
  const std::string e = errorOf<ExportError>([&] { prepareExport(r); });
  EXPECT_NE(e.find("missing key 'model_file'"), std::string::npos) << e;
  fs::remove_all(r.study_dir);
}

// An unsafe or incomplete set is refused before anything is written: no
// new file, and an existing file keeps its content.
TEST(HardwareExportTest, UnsafeOrIncompleteSetsWriteNothing) {
  const std::string out = tempPath("hw_existing.yaml");
  std::ofstream(out) << "previous content\n";
  const std::string base = baselineText();
  auto withLine = [&](const std::string& key, const std::string& line) {
    std::istringstream in(base);
    std::string text, current;
    while (std::getline(in, current)) {
      if (current.rfind(key + ":", 0) == 0) {
        if (!line.empty()) text += line + "\n";
      } else {
        text += current + "\n";
      }
    }
    const std::string path = tempPath("params_" + key + ".yaml");
    std::ofstream(path) << text;
    return path;
  };
  const struct {
    std::string file;
    std::string expected;
  } cases[] = {
      {withLine("k_1", "k_1: 0.9"), "field 'k_1': value 0.9 is outside the hardware range"},
      {withLine("i1_max", "i1_max: 0.0"), "field 'i1_max'"},
      {withLine("rate_cutoff_frequency", "rate_cutoff_frequency: 300"),
       "field 'rate_cutoff_frequency'"},
      {withLine("k_d", ""), "key 'k_d' is missing"},
      {withLine("link_length", "link_length: 0.2"), "field 'link_length'"},
  };
  for (const auto& c : cases) {
    const std::string e =
        errorOf<std::runtime_error>([&] { exportHardwareParams(fromParams(c.file), out); });
    EXPECT_NE(e.find(c.expected), std::string::npos) << e;
    EXPECT_NE(e.find(c.file), std::string::npos) << "names the file: " << e;
    EXPECT_EQ(readText(out), "previous content\n");
    std::remove(c.file.c_str());
  }
  for (const auto& entry : fs::directory_iterator(fs::path(out).parent_path())) {
    EXPECT_EQ(entry.path().string().find(out + ".tmp"), std::string::npos)
        << "temporary left behind: " << entry.path();
  }
  std::remove(out.c_str());
}

TEST(HardwareExportTest, MultiSpeedStudyFolderNamesItsSpeedFolders) {
  const std::string info = "{\"study\": \"lib\", \"git_revision\": \"abc\", \"model_file\": \"" +
                           std::string(kDefaultModelFile) + "\", \"model_hash\": \"" +
                           modelHashOfTree() + "\"}";
  const std::string dir = tempPath("study_library");
  fs::create_directories(dir);
  std::ofstream(dir + "/study_info.json") << info;
  const std::string speed_dir = makeStudy("study_library/speed_1.00", info, baselineText());
  ExportRequest r = fromParams("");
  r.params_file.clear();
  r.study_dir = dir;
  const std::string e = errorOf<ExportError>([&] { prepareExport(r); });
  EXPECT_NE(e.find("one per speed"), std::string::npos) << e;
  EXPECT_NE(e.find("speed_1.00"), std::string::npos) << e;
  r.study_dir = speed_dir;
  EXPECT_EQ(prepareExport(r).source_study, "lib");
  fs::remove_all(dir);
}

TEST(HardwareExportTest, ExactlyOneInputIsRequired) {
  ExportRequest r = fromParams("studies/fsm_baseline.yaml");
  r.study_dir = "somewhere";
  EXPECT_THROW(prepareExport(r), ExportError);
  r = fromParams("");
  EXPECT_THROW(prepareExport(r), ExportError);
}

}  // namespace
}  // namespace hoptune::sim
