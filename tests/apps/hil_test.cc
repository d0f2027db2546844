// Hardware in the loop and replay, end to end with the real binaries:
//  - `hoptune-controller` on loopback as the controller of a 5 s hop at
//    0.75 m/s (studies/fsm_baseline.yaml; on the model with stiction the
//    baseline falls at 1.0 m/s after 1.9 s, and hops 10 s at 0.75) gives the in-process run's
//    closed-loop trajectory bit for bit;
//  - replaying the sensor log that `hoptune simulate --sensor-log` wrote
//    reproduces the currents it logged exactly.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "robot/stream_log.h"
#include "running_controller.h"
#include "sim/fsm_source.h"
#include "sim/hardware_export.h"
#include "sim/recording_source.h"
#include "sim/run_output.h"
#include "sim/simulation.h"
#include "sim/udp_source.h"

namespace hoptune::apps::test {
namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

constexpr double kDuration = 5.0;  // a 5 s hop at 0.75 m/s

class HilTest : public ::testing::Test {
 protected:
  // The export and the in-process run (a 5 s run takes about 4 s of wall
  // time).
  static void SetUpTestSuite() {
    hardware_file_ = tempPath("hil_hw.yaml");
    sim::ExportRequest request;
    request.params_file = inTree("studies/fsm_baseline.yaml");
    request.model_file = inTree(sim::kDefaultModelFile);
    request.git_revision = "hil-test";
    request.speed = 0.75;
    hardware_ = sim::exportHardwareParams(request, hardware_file_);

    sim::KenkenModel model(sim::loadModelParams(inTree(sim::kDefaultModelFile)));
    sim::FsmSource fsm(hardware_.params);
    sim::RecordingSource recorder(fsm);
    sim::RunOptions options;
    options.duration = kDuration;
    in_process_ = sim::runSimulation(model, &recorder, options);
    rows_ = recorder.rows();
  }
  static void TearDownTestSuite() { std::remove(hardware_file_.c_str()); }

  static std::string hardware_file_;
  static robot::HardwareParams hardware_;
  static sim::RunResult in_process_;
  static std::vector<robot::SensorLogRow> rows_;
};

std::string HilTest::hardware_file_;
robot::HardwareParams HilTest::hardware_;
sim::RunResult HilTest::in_process_;
std::vector<robot::SensorLogRow> HilTest::rows_;

TEST_F(HilTest, UdpControllerGivesTheInProcessTrajectoryBitForBit) {
  ASSERT_EQ(in_process_.summary.end, sim::EndReason::kCompleted) << in_process_.summary.detail;
  ASSERT_GE(in_process_.summary.hops.size(), 8u);  // it really hops
  const std::string log = tempPath("hil_controller.log");
  // --clock frame: the simulator is not real time, so the watchdog follows
  // the frames' time stamps (robot_loop.h LoopConfig::frame_clock).
  RunningController controller =
      startController(hardware_file_, {"--clock", "frame", "--log", log});
  ASSERT_NE(controller.address.port, 0);

  sim::KenkenModel model(sim::loadModelParams(inTree(sim::kDefaultModelFile)));
  // 2 s per reply: generous on a loaded machine, and still never a hang.
  sim::UdpSource udp(controller.address, 2.0);
  sim::RunOptions options;
  options.duration = kDuration;
  const sim::RunResult hil = sim::runSimulation(model, &udp, options);
  ASSERT_EQ(controller.process->stop(), 0) << controller.process->errors();

  ASSERT_EQ(hil.summary.end, sim::EndReason::kCompleted) << hil.summary.detail;
  EXPECT_EQ(udp.framesSent(), rows_.size());
  EXPECT_EQ(udp.safeReplies(), 0u);
  EXPECT_EQ(hil.summary.steps, in_process_.summary.steps);
  ASSERT_EQ(hil.samples.size(), in_process_.samples.size());
  for (std::size_t i = 0; i < hil.samples.size(); ++i) {
    const sim::Sample& a = hil.samples[i];
    const sim::Sample& b = in_process_.samples[i];
    ASSERT_TRUE(sameBits(a.t, b.t)) << i;
    for (const auto& pair : {std::pair{a.q.x, b.q.x},
                             {a.q.z, b.q.z},
                             {a.q.phi, b.q.phi},
                             {a.q.q1, b.q.q1},
                             {a.q.q2, b.q.q2},
                             {a.q.q3, b.q.q3},
                             {a.u.xd, b.u.xd},
                             {a.u.zd, b.u.zd},
                             {a.u.phid, b.u.phid},
                             {a.u.q1d, b.u.q1d},
                             {a.u.q2d, b.u.q2d},
                             {a.u.q3d, b.u.q3d},
                             {a.hip_current, b.hip_current},
                             {a.knee_current, b.knee_current},
                             {a.hip.P1, b.hip.P1},
                             {a.knee.P2, b.knee.P2},
                             {a.hip.force, b.hip.force},
                             {a.knee.force, b.knee.force}}) {
      ASSERT_TRUE(sameBits(pair.first, pair.second)) << "sample " << i << " t = " << a.t;
    }
    ASSERT_EQ(a.phase, b.phase) << i;
    ASSERT_EQ(a.foot_switch, b.foot_switch) << i;
  }
  EXPECT_EQ(sim::timeSeriesCsv(hil.samples), sim::timeSeriesCsv(in_process_.samples));
  // The whole final state, every Q, U and Z (hydraulics) entry.
  const SimTK::State& fa = hil.final_state;
  const SimTK::State& fb = in_process_.final_state;
  ASSERT_EQ(fa.getNY(), fb.getNY());
  for (int i = 0; i < fa.getNY(); ++i) EXPECT_TRUE(sameBits(fa.getY()[i], fb.getY()[i])) << i;

  // The binary answered every frame with a fresh command, allocated nothing
  // in its loop, and logged every FSM transition.
  const std::string out = controller.process->output();
  EXPECT_NE(out.find(std::to_string(rows_.size()) + " frames: " + std::to_string(rows_.size()) +
                     " ok, 0 held, 0 safe"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("heap allocations in the loop: 0"), std::string::npos) << out;
  int transitions = 0;
  const std::string log_text = readFile(log);
  for (std::size_t at = log_text.find(" fsm "); at != std::string::npos;
       at = log_text.find(" fsm ", at + 1)) {
    ++transitions;
  }
  EXPECT_GE(transitions, 4 * static_cast<int>(in_process_.summary.hops.size()));
  std::remove(log.c_str());
}

TEST(apps_replay, ReplayOfALoggedSimulationReproducesTheLoggedCurrentsExactly) {
  // A 2 s in-process run of the baseline at 0.75 m/s through the command line,
  // logging every controller sample (sensor frame and applied currents).
  const std::string sensor_log = tempPath("replay_sensor.csv");
  const std::string commands = tempPath("replay_commands.csv");
  const std::string hw = tempPath("replay_hw.yaml");
  ProcessResult r =
      runProcess({HOPTUNE_BINARY, "simulate", "--controller", "fsm", "--params",
                  inTree("studies/fsm_baseline.yaml"), "--speed", "0.75", "--duration", "2",
                  "--quiet", "--out", tempPath("replay_sim"), "--sensor-log", sensor_log});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  r = runProcess({HOPTUNE_BINARY, "export", "--params", inTree("studies/fsm_baseline.yaml"),
                  "--speed", "0.75", "--out", hw});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = runProcess({HOPTUNE_CONTROLLER_BINARY, "--params", hw, "--limits", robotLimitsFile(),
                  "--replay", sensor_log, "--out", commands, "--log", tempPath("replay.log")});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("heap allocations in the loop: 0"), std::string::npos) << r.out;

  const std::vector<robot::SensorLogRow> logged = robot::readSensorLog(sensor_log);
  ASSERT_EQ(logged.size(), 4000u);  // one per 0.5 ms sample of 2 s
  const std::vector<robot::CommandFrame> replayed =
      robot::parseCommandLog(readFile(commands), commands);
  ASSERT_EQ(replayed.size(), logged.size());
  int nonzero = 0;
  for (std::size_t i = 0; i < logged.size(); ++i) {
    ASSERT_TRUE(logged[i].has_command);
    ASSERT_EQ(replayed[i].seq, logged[i].seq);
    ASSERT_EQ(replayed[i].status, robot::CommandStatus::kOk) << i;
    ASSERT_TRUE(sameBits(replayed[i].command.i1, logged[i].command.i1)) << i;
    ASSERT_TRUE(sameBits(replayed[i].command.i2, logged[i].command.i2)) << i;
    nonzero += logged[i].command.i1 != 0.0;
  }
  EXPECT_GT(nonzero, 2000);  // the currents compared are real commands
  // The replay's log has the FSM transitions of the run: about 4 per hop.
  const std::string log_text = readFile(tempPath("replay.log"));
  EXPECT_NE(log_text.find("fsm td_"), std::string::npos) << log_text;
  EXPECT_NE(log_text.find("fsm lift_off"), std::string::npos) << log_text;
  for (const std::string& path : {sensor_log, commands, hw, tempPath("replay.log")}) {
    std::remove(path.c_str());
  }
  std::filesystem::remove_all(tempPath("replay_sim"));
}

}  // namespace
}  // namespace hoptune::apps::test
