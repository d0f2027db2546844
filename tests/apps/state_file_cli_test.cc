// `hoptune simulate --initial FILE` with a state file that carries the
// controller's memory (what `hoptune poincare` writes as
// fixed_point_state.json), and the checks on `hoptune poincare`'s basin
// options.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "child_process.h"
#include "controller/fsm_params.h"
#include "sim/controller_state_json.h"
#include "sim/kenken_model.h"
#include "sim/stride_map.h"

namespace hoptune::apps::test {
namespace {

namespace fs = std::filesystem;

// The restored run continues the stride: its first flight apex falls in the
// sample interval that ends where the stride map's next section point is.
// A controller restarted fresh would place the foot from a zero speed
// estimate and reach that apex at another time.
TEST(state_file_cli, SimulateFromAStateFileContinuesTheStride) {
  controller::FsmParams p = controller::readFsmParams(inTree("studies/fsm_baseline.yaml"));
  p.xdot_d = 0.0;
  const sim::KenkenStrideMap map(sim::loadModelParams(inTree("studies/models/kenken.yaml")), p,
                                 1e-7);
  const sim::StrideResult start = map.converge(sim::InitialCondition{}, 2);
  ASSERT_TRUE(start.ok) << start.reason;
  const sim::StrideResult next = map.apply(start.next);
  ASSERT_TRUE(next.ok) << next.reason;

  const std::string state = tempPath("cli_state.json");
  {
    sim::KenkenModel model(map.model());
    SimTK::State s;
    controller::FsmState fsm;
    map.unpack(model, start.next, s, fsm);
    const sim::ControllerSnapshot snap{fsm, 0.0};
    sim::saveStateJson(model, s, state, &snap);
  }
  const std::string out = tempPath("cli_state_run");
  const ProcessResult r =
      runProcess({HOPTUNE_BINARY, "simulate", "--controller", "fsm", "--params",
                  inTree("studies/fsm_baseline.yaml"), "--speed", "0", "--initial", state,
                  "--duration", "0.8", "--accuracy", "1e-7", "--quiet", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json summary = nlohmann::json::parse(readFile(out + "/summary.json"));
  EXPECT_EQ(summary.value("controller_state", std::string()), "restored from " + state);
  ASSERT_TRUE(summary.contains("apex_times") && !summary["apex_times"].empty()) << summary.dump();
  const double T = map.model().simulation.control_period;
  const double apex = summary["apex_times"][0].get<double>();
  EXPECT_NEAR(std::ceil(apex / T) * T, next.next.time, 1e-9) << "apex at " << apex;
  std::remove(state.c_str());
  fs::remove_all(out);
}

TEST(state_file_cli, UnknownBasinStateIsRefusedBeforeAnyWork) {
  const std::string out = tempPath("cli_basin");
  const ProcessResult r =
      runProcess({HOPTUNE_BINARY, "poincare", "--basin", "3", "--basin-states", "z,bogus",
                  "--out", out});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--basin-states"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bogus"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace hoptune::apps::test
