#pragma once
/// @file
/// Hardware in the loop: an InputSource that plays the robot towards a
/// running `hoptune-controller`. Every control sample it sends the sensor
/// reading as a sensor frame (controller/frame_protocol.h) and blocks until
/// the command frame that echoes its sequence number comes back, then hands
/// that command to the plant. The frame carries the same doubles the
/// in-process FsmSource gets, and the binary runs the same controller code,
/// so the closed loop is the in-process one, bit for bit (tests/apps).
///
/// No reply within the timeout throws, which the sampler turns into a run
/// that ends with EndReason::kControllerError and the message; a run never
/// hangs. There are no retries: a resent frame would be refused as a repeat
/// by the controller's safety monitor. Replies from another address, that
/// do not decode, or that echo an older sequence number (a late reply, or
/// the controller's unsolicited watchdog frame) are skipped.

#include <cstdint>
#include <string>

#include "robot/frame_protocol.h"
#include "robot/udp_link.h"
#include "sim/control_sampler.h"

namespace hoptune::sim {

class UdpSource : public InputSource {
 public:
  /// `controller`: where hoptune-controller listens; `timeout`: longest wait
  /// for each reply [s]. Opens a socket on an ephemeral port; throws
  /// robot::UdpError.
  explicit UdpSource(const robot::UdpPeer& controller, double timeout = 0.1);

  controller::CurrentCommand update(const controller::SensorReading& reading) override;
  /// The FSM phase the controller reported with its last reply.
  int phase() const override { return phase_; }

  std::uint64_t framesSent() const { return seq_; }
  /// Replies with status SAFE received.
  std::uint64_t safeReplies() const { return safe_replies_; }
  /// Datagrams skipped (foreign, undecodable or stale).
  std::uint64_t skipped() const { return skipped_; }

 private:
  robot::UdpSocket socket_;
  robot::UdpPeer controller_;
  double timeout_;
  std::uint64_t seq_ = 0;
  int phase_ = -1;
  std::uint64_t safe_replies_ = 0;
  std::uint64_t skipped_ = 0;
};

}  // namespace hoptune::sim
