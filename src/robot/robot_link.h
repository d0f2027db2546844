#pragma once
/// @file
/// The loop's passes over the UDP link: who the robot is, what is ignored,
/// and where each command frame goes (docs/robot_protocol.md, "Transport").
///
///  - The robot's address is fixed: given (`--robot HOST:PORT`), or latched
///    from the sender of the first valid frame (one the safety monitor
///    accepts; a refused or undecodable datagram latches nothing). Once
///    known it never changes.
///  - A datagram from any other address is a stranger's: ignored (no reply,
///    no change of the loop's state: not decoded, not checked, the frame
///    clock does not move) and counted. Only the watchdog runs, as between
///    datagrams, since a stranger's traffic must not keep the robot's safe
///    frame from going out.
///  - Every command frame goes to the robot: answers, the watchdog's safe
///    frame (between datagrams, on an undecodable datagram, on a
///    stranger's), the stop's. Before the robot is known, a frame's answer
///    goes to its sender.
///
/// Pure apart from the caller's sockets: the caller receives, calls one
/// serve function, and sends `reply` to `Outgoing::to` when `send` is set.
/// Allocates nothing.

#include <cstddef>
#include <cstdint>

#include "robot/robot_loop.h"
#include "robot/udp_link.h"

namespace hoptune::robot {

/// Who the robot is.
struct RobotPeer {
  bool known = false;            ///< Given, or latched.
  UdpPeer address;               ///< The robot's address, once known.
  std::uint64_t strangers = 0;   ///< Datagrams from other addresses, ignored.
};

/// A robot given by address (`--robot`).
RobotPeer givenRobot(const UdpPeer& address);

/// Where a pass's command frame goes.
struct Outgoing {
  bool send = false;
  UdpPeer to;
};

/// One datagram of `size` bytes from `from`, received at monitor time `now`.
Outgoing serveDatagram(const std::uint8_t* data, std::size_t size, const UdpPeer& from, double now,
                       const LoopConfig& config, LoopState& state, RobotPeer& robot,
                       CommandFrame& reply, LoopEvents& events);

/// No datagram before the wait ended: the watchdog (handleIdle()).
Outgoing serveIdle(double now, const LoopConfig& config, LoopState& state, const RobotPeer& robot,
                   CommandFrame& reply, LoopEvents& events);

/// Stop signal `signal`: the safe state, and its safe frame to the robot
/// when it is known (handleStop()).
Outgoing serveStop(double now, int signal, const LoopConfig& config, LoopState& state,
                   const RobotPeer& robot, CommandFrame& reply, LoopEvents& events);

}  // namespace hoptune::robot
