#include "sim/udp_source.h"

#include <chrono>
#include <stdexcept>

#include "common/exact_number.h"

namespace hoptune::sim {

UdpSource::UdpSource(const robot::UdpPeer& controller, double timeout)
    : socket_(robot::UdpPeer{0, 0}), controller_(controller), timeout_(timeout) {}

controller::CurrentCommand UdpSource::update(const controller::SensorReading& reading) {
  using Clock = std::chrono::steady_clock;
  robot::SensorFrame frame;
  frame.seq = ++seq_;
  frame.reading = reading;
  robot::SensorFrameBytes bytes;
  robot::encodeSensorFrame(frame, bytes);
  const std::string where = "controller at udp://" + robot::toString(controller_);
  if (!socket_.send(bytes.data(), bytes.size(), controller_)) {
    throw std::runtime_error(where + ": cannot send sensor frame seq " + std::to_string(frame.seq));
  }
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_);
  std::uint8_t buffer[2 * robot::kCommandFrameSize];
  while (true) {
    const double remaining = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (remaining <= 0.0) {
      throw std::runtime_error(
          where + ": no reply to sensor frame seq " + std::to_string(frame.seq) +
          " (t = " + common::formatExact(reading.t) + " s) within " +
          common::formatExact(timeout_ * 1000.0) + " ms; is hoptune-controller running?");
    }
    robot::UdpPeer from;
    const long n = socket_.receive(buffer, sizeof buffer, remaining, from);
    if (n == robot::UdpSocket::kTimeout || n == robot::UdpSocket::kInterrupted) continue;
    robot::CommandFrame reply;
    if (from.address != controller_.address || from.port != controller_.port ||
        robot::decodeCommandFrame(buffer, static_cast<std::size_t>(n), reply) !=
            robot::DecodeError::kNone ||
        reply.seq != frame.seq) {
      ++skipped_;
      continue;
    }
    phase_ = reply.phase;
    if (reply.status == robot::CommandStatus::kSafe) ++safe_replies_;
    return reply.command;
  }
}

}  // namespace hoptune::sim
