// State files are checked before a run starts: format, types and
// plausibility against the model (issue 18, finding 8). A file written by
// saveStateJson() loads; damaged copies are refused naming file and key.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/kenken_model.h"
#include "sim/model_params.h"
#include "test_util.h"

namespace hoptune::sim {
namespace {

class StateFileTest : public ::testing::Test {
 protected:
  StateFileTest()
      : model_(loadModelParams(test::sourceDir() + "/studies/models/kenken.yaml")),
        path_(test::tempPath("state.json")) {
    saveStateJson(model_, model_.initialState(InitialCondition{}), path_);
    std::ifstream in(path_);
    in >> good_;
  }

  // The message checkStateFile() gives for `j`, after the file's path.
  std::string errorOf(const nlohmann::json& j) {
    std::ofstream(path_) << j.dump(2);
    try {
      checkStateFile(model_, path_);
    } catch (const StateFileError& e) {
      return std::string(e.what()).substr(path_.size());
    }
    return "(accepted)";
  }

  KenkenModel model_;
  std::string path_;
  nlohmann::json good_;
};

TEST_F(StateFileTest, WrittenStateLoadsBack) {
  EXPECT_EQ(errorOf(good_), "(accepted)");
  SimTK::State s = model_.initialState(InitialCondition{});
  loadStateJson(model_, s, path_);
  EXPECT_DOUBLE_EQ(model_.configuration(s).z, good_["q"]["z"].get<double>());
}

TEST_F(StateFileTest, ImplausibleAndMalformedStatesAreRefused) {
  nlohmann::json j = good_;
  j["q"]["q2"] = good_["q"]["q2"].get<double>() - 3.0;  // 3 rad past the knee stop
  EXPECT_NE(errorOf(j).find(": key 'q.q2' = "), std::string::npos);
  EXPECT_NE(errorOf(j).find("is outside the plausible range [-2.3049"), std::string::npos) << errorOf(j);
  EXPECT_NE(errorOf(j).find(", -0.3794] (rad, the knee stops ± 0.2 rad)"), std::string::npos);
  j = good_;
  j["hip"]["c1"] = -1e12 / 14e6;  // a pressure of −1e12 Pa
  EXPECT_NE(errorOf(j).find(": key 'hip.c1' = "), std::string::npos) << errorOf(j);
  j = good_;
  j["u"]["x"] = 1e300;
  EXPECT_EQ(errorOf(j), ": key 'u.x' = 1e+300 is outside the plausible range [-20, 20] (m/s)");
  j = good_;
  j["u"]["z"] = "fast";
  EXPECT_EQ(errorOf(j), ": key 'u.z' = \"fast\" is not a number");
  j = good_;
  j.erase("knee");
  EXPECT_EQ(errorOf(j), ": key 'knee' must be an object of numbers");
  j = good_;
  j["t"] = 1e300;
  EXPECT_EQ(errorOf(j), ": key 't' = 1e+300 is outside the plausible range [-1000000, 1000000] (s)");
  j = good_;
  j.erase("format");
  EXPECT_NE(errorOf(j).find(": key 'format' must be \"hoptune-state-1\""), std::string::npos);
  j["format"] = 1;  // found by fuzz_state_file: nlohmann's type_error escaped
  EXPECT_NE(errorOf(j).find(": key 'format' must be \"hoptune-state-1\""), std::string::npos);
  EXPECT_NE(errorOf(nlohmann::json::array()).find("a state file is a JSON object"), std::string::npos);
}

}  // namespace
}  // namespace hoptune::sim
