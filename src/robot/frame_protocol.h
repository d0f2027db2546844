#pragma once
/// @file
/// The binary frame protocol between the robot's I/O (or the simulator
/// standing in for it) and the controller binary: one fixed-size UDP
/// datagram per 0.5 ms sample each way. docs/robot_protocol.md is the
/// specification; this file implements it.
///
/// Every field is little-endian; doubles are IEEE 754 binary64, so the
/// controller gets exactly the doubles the sender had. A frame ends with a
/// CRC-32 (checksum.h) of all bytes before it.
///
/// Sensor frame, robot → controller, 76 bytes:
///   off size field
///    0   4   magic "HTSF" (bytes 48 54 53 46)
///    4   2   version, kProtocolVersion
///    6   2   flags: bit 0 = foot switch closed; other bits must be 0
///    8   8   seq, sequence number, uint64, increases by 1 per sample
///   16   8   t, time stamp of the sample [s]
///   24   8   x [m]    32 8 z [m]    40 8 φ [rad]
///   48   8   q1 [rad] 56 8 q2 [rad] 64 8 q3 [rad]
///   72   4   CRC-32 of bytes 0–71
///
/// Command frame, controller → robot, 48 bytes:
///   off size field
///    0   4   magic "HTCF" (bytes 48 54 43 46)
///    4   2   version, kProtocolVersion
///    6   1   status: 0 ok, 1 held (frame refused, last command repeated),
///            2 safe (safe state, zero currents)
///    7   1   FSM phase (fsm_controller.h Phase: 0 HOLD … 5 FALLEN)
///    8   8   seq of the sensor frame answered (echo)
///   16   8   t of the sensor frame answered (echo) [s]
///   24   8   i1, hip servovalve current [A]
///   32   8   i2, knee servovalve current [A]
///   40   1   event: the safety event of this frame (safety_monitor.h
///            SafetyEvent), 0 = none
///   41   3   reserved, zero
///   44   4   CRC-32 of bytes 0–43
///
/// Encoding and decoding never allocate.

#include <array>
#include <cstddef>
#include <cstdint>

#include "controller/controller_io.h"

namespace hoptune::robot {

inline constexpr std::uint16_t kProtocolVersion = 1;
inline constexpr std::size_t kSensorFrameSize = 76;
inline constexpr std::size_t kCommandFrameSize = 48;
/// "HTSF" and "HTCF" read as little-endian uint32.
inline constexpr std::uint32_t kSensorFrameMagic = 0x46535448u;
inline constexpr std::uint32_t kCommandFrameMagic = 0x46435448u;

using SensorFrameBytes = std::array<std::uint8_t, kSensorFrameSize>;
using CommandFrameBytes = std::array<std::uint8_t, kCommandFrameSize>;

/// One sensor sample as sent by the robot.
struct SensorFrame {
  std::uint64_t seq = 0;
  controller::SensorReading reading;
};

/// What the controller did with a sensor frame.
enum class CommandStatus : std::uint8_t {
  kOk = 0,    ///< Fresh FSM command for this frame.
  kHeld = 1,  ///< Frame refused; the last command is repeated.
  kSafe = 2,  ///< Safe state: zero currents.
};

/// One command as sent back by the controller.
struct CommandFrame {
  std::uint64_t seq = 0;  ///< Echo of the sensor frame's seq.
  double t = 0.0;         ///< Echo of the sensor frame's time stamp [s].
  controller::CurrentCommand command;
  CommandStatus status = CommandStatus::kOk;
  std::uint8_t phase = 0;  ///< controller::Phase of the FSM after the frame.
  std::uint8_t event = 0;  ///< SafetyEvent of this frame, 0 = none.
};

/// Why a datagram is not a valid frame.
enum class DecodeError {
  kNone,
  kWrongSize,
  kBadMagic,
  kBadVersion,
  kBadCrc,
  kBadFlags,   ///< Reserved flag bits set (sensor frame).
  kBadStatus,  ///< Unknown status or non-zero reserved bytes (command frame).
};

void encodeSensorFrame(const SensorFrame& frame, SensorFrameBytes& out);
void encodeCommandFrame(const CommandFrame& frame, CommandFrameBytes& out);

/// Decodes `size` bytes; `out` is written only when NONE is returned. The
/// values themselves (NaN, ranges, sequence) are not judged here: that is
/// the safety monitor's job.
DecodeError decodeSensorFrame(const std::uint8_t* data, std::size_t size, SensorFrame& out);
DecodeError decodeCommandFrame(const std::uint8_t* data, std::size_t size, CommandFrame& out);

const char* toString(DecodeError error);
const char* toString(CommandStatus status);

}  // namespace hoptune::robot
