// The hardware-in-the-loop source: sends the exact reading, waits for the
// reply that echoes its sequence number, skips stale and foreign
// datagrams, and never hangs: no reply ends the run with a clear error.
#include "sim/udp_source.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>

#include "sim/fsm_source.h"
#include "sim/simulation.h"
#include "test_util.h"

namespace hoptune::sim {
namespace {

using robot::UdpPeer;
using robot::UdpSocket;

constexpr UdpPeer kLoopbackAnyPort{0x7F000001u, 0};

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(UdpSourceTest, NoReplyIsAClearErrorWithinTheTimeout) {
  UdpSocket silent(kLoopbackAnyPort);  // bound, never answers
  UdpSource source(silent.local(), 0.05);
  const auto start = std::chrono::steady_clock::now();
  try {
    source.update(controller::SensorReading{});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no reply to sensor frame seq 1"), std::string::npos)
        << e.what();
  }
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(waited, 0.05);
  EXPECT_LT(waited, 2.0);  // generous: the machine may be loaded
}

TEST(UdpSourceTest, ExactReadingOutAndMatchingReplyIn) {
  UdpSocket responder(kLoopbackAnyPort);
  robot::SensorFrame received;
  std::thread thread([&] {
    std::uint8_t buffer[128];
    UdpPeer from;
    const long n = responder.receive(buffer, sizeof buffer, 5.0, from);
    ASSERT_EQ(robot::decodeSensorFrame(buffer, static_cast<std::size_t>(n), received),
              robot::DecodeError::kNone);
    robot::CommandFrame reply;
    reply.seq = received.seq - 1;  // a late reply to an earlier frame
    reply.command = {0.009, 0.009};
    robot::CommandFrameBytes bytes;
    robot::encodeCommandFrame(reply, bytes);
    responder.send(bytes.data(), bytes.size(), from);
    const std::uint8_t garbage[5] = {1, 2, 3, 4, 5};
    responder.send(garbage, sizeof garbage, from);
    reply.seq = received.seq;
    reply.t = received.reading.t;
    reply.command = {-0.001, 0.002};
    reply.phase = 2;
    reply.status = robot::CommandStatus::kOk;
    robot::encodeCommandFrame(reply, bytes);
    responder.send(bytes.data(), bytes.size(), from);
  });
  UdpSource source(responder.local(), 5.0);
  controller::SensorReading r;
  r.t = 0.0005;
  r.x = 0.1 / 3.0;
  r.z = 0.5415456728150203;
  r.q2 = -1.2529726228670157;
  r.foot_switch = true;
  const controller::CurrentCommand c = source.update(r);
  thread.join();
  EXPECT_EQ(received.seq, 1u);
  EXPECT_TRUE(sameBits(received.reading.x, r.x));
  EXPECT_TRUE(sameBits(received.reading.q2, r.q2));
  EXPECT_TRUE(received.reading.foot_switch);
  EXPECT_EQ(c.i1, -0.001);
  EXPECT_EQ(c.i2, 0.002);
  EXPECT_EQ(source.phase(), 2);
  EXPECT_EQ(source.skipped(), 2u);
}

TEST(UdpSourceTest, SilentControllerEndsTheRunAsAControllerError) {
  UdpSocket silent(kLoopbackAnyPort);
  UdpSource source(silent.local(), 0.02);
  KenkenModel model(loadModelParams(test::sourceDir() + "/studies/models/kenken.yaml"));
  RunOptions options;
  options.duration = 0.1;
  const RunResult result = runSimulation(model, &source, options);
  EXPECT_EQ(result.summary.end, EndReason::kControllerError);
  EXPECT_NE(result.summary.detail.find("no reply"), std::string::npos) << result.summary.detail;
  EXPECT_LT(result.summary.duration_simulated, 0.01);
}

}  // namespace
}  // namespace hoptune::sim
