#include "robot/robot_link.h"

namespace hoptune::robot {
namespace {

Outgoing toRobot(bool send, const RobotPeer& robot) {
  Outgoing out;
  out.send = send && robot.known;
  out.to = robot.address;
  return out;
}

}  // namespace

RobotPeer givenRobot(const UdpPeer& address) {
  RobotPeer robot;
  robot.known = true;
  robot.address = address;
  return robot;
}

Outgoing serveDatagram(const std::uint8_t* data, std::size_t size, const UdpPeer& from, double now,
                       const LoopConfig& config, LoopState& state, RobotPeer& robot,
                       CommandFrame& reply, LoopEvents& events) {
  if (robot.known && from != robot.address) {
    // a stranger's datagram → ignored; only the watchdog runs
    ++robot.strangers;
    LoopEvent e;
    e.kind = LoopEvent::Kind::kSafety;
    e.safety = SafetyEvent::kStranger;
    e.now = config.frame_clock ? state.clock : now;
    e.count = size;
    e.peer_address = from.address;
    e.peer_port = from.port;
    pushEvent(events, state, e);
    return serveIdle(now, config, state, robot, reply, events);
  }
  const bool answer = handleDatagram(data, size, now, config, state, reply, events);
  if (!robot.known && state.safety.have_valid) {
    // the first valid frame → its sender is the robot, for good
    robot.known = true;
    robot.address = from;
    LoopEvent e;
    e.kind = LoopEvent::Kind::kRobotLatched;
    e.now = config.frame_clock ? state.clock : now;
    e.seq = reply.seq;
    e.t = reply.t;
    e.peer_address = from.address;
    e.peer_port = from.port;
    pushEvent(events, state, e);
  }
  Outgoing out;
  out.send = answer;
  out.to = robot.known ? robot.address : from;
  return out;
}

Outgoing serveIdle(double now, const LoopConfig& config, LoopState& state, const RobotPeer& robot,
                   CommandFrame& reply, LoopEvents& events) {
  return toRobot(handleIdle(now, config, state, reply, events), robot);
}

Outgoing serveStop(double now, int signal, const LoopConfig& config, LoopState& state,
                   const RobotPeer& robot, CommandFrame& reply, LoopEvents& events) {
  reply = handleStop(now, signal, config, state, events);
  return toRobot(true, robot);
}

}  // namespace hoptune::robot
