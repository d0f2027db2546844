#include "robot/frame_protocol.h"

#include <cstring>
#include <limits>

#include "common/checksum.h"

namespace hoptune::robot {

static_assert(std::numeric_limits<double>::is_iec559, "the protocol sends IEEE 754 doubles");

namespace {

// Little-endian writers and readers, independent of the host's byte order.
void putU16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void putU32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void putU64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void putF64(std::uint8_t* p, double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  putU64(p, bits);
}
std::uint16_t getU16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t getU32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
std::uint64_t getU64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
double getF64(const std::uint8_t* p) {
  const std::uint64_t bits = getU64(p);
  double v = 0.0;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

constexpr std::uint16_t kFootSwitchFlag = 1u;

// Common header and trailer checks of a frame of `size_expected` bytes.
DecodeError checkEnvelope(const std::uint8_t* data, std::size_t size, std::size_t size_expected,
                          std::uint32_t magic) {
  if (data == nullptr || size != size_expected) return DecodeError::kWrongSize;
  if (getU32(data) != magic) return DecodeError::kBadMagic;
  if (getU16(data + 4) != kProtocolVersion) return DecodeError::kBadVersion;
  if (getU32(data + size - 4) != common::crc32(data, size - 4)) return DecodeError::kBadCrc;
  return DecodeError::kNone;
}

}  // namespace

void encodeSensorFrame(const SensorFrame& frame, SensorFrameBytes& out) {
  std::uint8_t* p = out.data();
  const controller::SensorReading& r = frame.reading;
  putU32(p, kSensorFrameMagic);
  putU16(p + 4, kProtocolVersion);
  putU16(p + 6, r.foot_switch ? kFootSwitchFlag : 0u);
  putU64(p + 8, frame.seq);
  putF64(p + 16, r.t);
  putF64(p + 24, r.x);
  putF64(p + 32, r.z);
  putF64(p + 40, r.phi);
  putF64(p + 48, r.q1);
  putF64(p + 56, r.q2);
  putF64(p + 64, r.q3);
  putU32(p + 72, common::crc32(p, 72));
}

void encodeCommandFrame(const CommandFrame& frame, CommandFrameBytes& out) {
  std::uint8_t* p = out.data();
  putU32(p, kCommandFrameMagic);
  putU16(p + 4, kProtocolVersion);
  p[6] = static_cast<std::uint8_t>(frame.status);
  p[7] = frame.phase;
  putU64(p + 8, frame.seq);
  putF64(p + 16, frame.t);
  putF64(p + 24, frame.command.i1);
  putF64(p + 32, frame.command.i2);
  p[40] = frame.event;
  p[41] = p[42] = p[43] = 0;
  putU32(p + 44, common::crc32(p, 44));
}

DecodeError decodeSensorFrame(const std::uint8_t* data, std::size_t size, SensorFrame& out) {
  const DecodeError envelope = checkEnvelope(data, size, kSensorFrameSize, kSensorFrameMagic);
  if (envelope != DecodeError::kNone) return envelope;
  const std::uint16_t flags = getU16(data + 6);
  if ((flags & ~kFootSwitchFlag) != 0) return DecodeError::kBadFlags;
  out.seq = getU64(data + 8);
  controller::SensorReading& r = out.reading;
  r.foot_switch = (flags & kFootSwitchFlag) != 0;
  r.t = getF64(data + 16);
  r.x = getF64(data + 24);
  r.z = getF64(data + 32);
  r.phi = getF64(data + 40);
  r.q1 = getF64(data + 48);
  r.q2 = getF64(data + 56);
  r.q3 = getF64(data + 64);
  return DecodeError::kNone;
}

DecodeError decodeCommandFrame(const std::uint8_t* data, std::size_t size, CommandFrame& out) {
  const DecodeError envelope = checkEnvelope(data, size, kCommandFrameSize, kCommandFrameMagic);
  if (envelope != DecodeError::kNone) return envelope;
  if (data[6] > static_cast<std::uint8_t>(CommandStatus::kSafe) || data[41] != 0 || data[42] != 0 ||
      data[43] != 0) {
    return DecodeError::kBadStatus;
  }
  out.status = static_cast<CommandStatus>(data[6]);
  out.phase = data[7];
  out.seq = getU64(data + 8);
  out.t = getF64(data + 16);
  out.command.i1 = getF64(data + 24);
  out.command.i2 = getF64(data + 32);
  out.event = data[40];
  return DecodeError::kNone;
}

const char* toString(DecodeError error) {
  switch (error) {
    case DecodeError::kNone: return "none";
    case DecodeError::kWrongSize: return "wrong_size";
    case DecodeError::kBadMagic: return "bad_magic";
    case DecodeError::kBadVersion: return "bad_version";
    case DecodeError::kBadCrc: return "bad_crc";
    case DecodeError::kBadFlags: return "bad_flags";
    case DecodeError::kBadStatus: return "bad_status";
  }
  return "unknown";
}

const char* toString(CommandStatus status) {
  switch (status) {
    case CommandStatus::kOk: return "ok";
    case CommandStatus::kHeld: return "held";
    case CommandStatus::kSafe: return "safe";
  }
  return "unknown";
}

}  // namespace hoptune::robot
