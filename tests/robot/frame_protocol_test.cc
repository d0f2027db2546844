// The UDP frame protocol: the byte layout of docs/robot_protocol.md, exact
// round trips, each decode error, and a seeded fuzz of the parser.
#include "robot/frame_protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "common/checksum.h"

namespace hoptune::robot {
namespace {

SensorFrame sampleFrame() {
  SensorFrame f;
  f.seq = 0x0102030405060708ull;
  f.reading.t = 1.5;
  f.reading.x = -0.25;
  f.reading.z = 0.5;
  f.reading.phi = 0.1;
  f.reading.q1 = -0.4;
  f.reading.q2 = -1.2529726228670157;
  f.reading.q3 = -1.25;
  f.reading.foot_switch = true;
  return f;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(robot_frame_protocol, SensorFrameByteLayoutIsLittleEndian) {
  SensorFrameBytes b;
  encodeSensorFrame(sampleFrame(), b);
  const std::uint8_t head[] = {'H', 'T', 'S', 'F', 1, 0, 1, 0,   // magic, version, flags
                               8,   7,   6,   5,   4, 3, 2, 1};  // seq
  EXPECT_EQ(std::memcmp(b.data(), head, sizeof head), 0);
  // t = 1.5 = 0x3FF8000000000000, little-endian.
  const std::uint8_t t[] = {0, 0, 0, 0, 0, 0, 0xF8, 0x3F};
  EXPECT_EQ(std::memcmp(b.data() + 16, t, 8), 0);
  // z = 0.5 = 0x3FE0000000000000 at offset 32.
  const std::uint8_t z[] = {0, 0, 0, 0, 0, 0, 0xE0, 0x3F};
  EXPECT_EQ(std::memcmp(b.data() + 32, z, 8), 0);
  const std::uint32_t crc = common::crc32(b.data(), 72);
  EXPECT_EQ(b[72], crc & 0xFF);
  EXPECT_EQ(b[75], crc >> 24);
}

TEST(robot_frame_protocol, CommandFrameByteLayout) {
  CommandFrame c;
  c.seq = 42;
  c.t = 1.5;
  c.command = {0.01, -0.005};
  c.status = CommandStatus::kHeld;
  c.phase = 4;
  c.event = 3;
  CommandFrameBytes b;
  encodeCommandFrame(c, b);
  const std::uint8_t head[] = {'H', 'T', 'C', 'F', 1, 0, 1, 4, 42, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(std::memcmp(b.data(), head, sizeof head), 0);
  EXPECT_EQ(b[40], 3);
  EXPECT_EQ(b[41] | b[42] | b[43], 0);
  CommandFrame back;
  ASSERT_EQ(decodeCommandFrame(b.data(), b.size(), back), DecodeError::kNone);
  EXPECT_EQ(back.seq, 42u);
  EXPECT_EQ(back.status, CommandStatus::kHeld);
  EXPECT_EQ(back.phase, 4);
  EXPECT_EQ(back.event, 3);
  EXPECT_TRUE(sameBits(back.command.i1, 0.01));
  EXPECT_TRUE(sameBits(back.command.i2, -0.005));
}

TEST(robot_frame_protocol, RoundTripKeepsEveryBitEvenOfNonFiniteValues) {
  SensorFrame f = sampleFrame();
  f.reading.x = std::numeric_limits<double>::quiet_NaN();
  f.reading.z = -std::numeric_limits<double>::infinity();
  f.reading.phi = -0.0;
  f.reading.q1 = std::numeric_limits<double>::denorm_min();
  SensorFrameBytes b;
  encodeSensorFrame(f, b);
  SensorFrame back;
  ASSERT_EQ(decodeSensorFrame(b.data(), b.size(), back), DecodeError::kNone);
  EXPECT_EQ(back.seq, f.seq);
  EXPECT_EQ(back.reading.foot_switch, true);
  for (double controller::SensorReading::*m :
       {&controller::SensorReading::t, &controller::SensorReading::x, &controller::SensorReading::z, &controller::SensorReading::phi,
        &controller::SensorReading::q1, &controller::SensorReading::q2, &controller::SensorReading::q3}) {
    EXPECT_TRUE(sameBits(back.reading.*m, f.reading.*m));
  }
}

TEST(robot_frame_protocol, EachDecodeError) {
  SensorFrameBytes good;
  encodeSensorFrame(sampleFrame(), good);
  SensorFrame out;
  EXPECT_EQ(decodeSensorFrame(good.data(), 75, out), DecodeError::kWrongSize);
  EXPECT_EQ(decodeSensorFrame(nullptr, 76, out), DecodeError::kWrongSize);
  auto resealed = [](SensorFrameBytes b) {
    const std::uint32_t crc = common::crc32(b.data(), 72);
    for (int i = 0; i < 4; ++i) b[72 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
    return b;
  };
  SensorFrameBytes b = good;
  b[0] = 'X';
  EXPECT_EQ(decodeSensorFrame(resealed(b).data(), 76, out), DecodeError::kBadMagic);
  b = good;
  b[4] = 2;
  EXPECT_EQ(decodeSensorFrame(resealed(b).data(), 76, out), DecodeError::kBadVersion);
  b = good;
  b[6] = 0x03;
  EXPECT_EQ(decodeSensorFrame(resealed(b).data(), 76, out), DecodeError::kBadFlags);
  b = good;
  b[20] ^= 0x10;
  EXPECT_EQ(decodeSensorFrame(b.data(), 76, out), DecodeError::kBadCrc);
  // A command frame is not a sensor frame, and vice versa.
  CommandFrameBytes c;
  encodeCommandFrame(CommandFrame{}, c);
  EXPECT_EQ(decodeSensorFrame(c.data(), c.size(), out), DecodeError::kWrongSize);
  CommandFrame cout;
  EXPECT_EQ(decodeCommandFrame(good.data(), 48, cout), DecodeError::kBadMagic);
}

// Every single corrupted byte at every position is caught: CRC-32 detects
// all error bursts up to 32 bits.
TEST(robot_frame_protocol, EverySingleByteCorruptionIsRefused) {
  SensorFrameBytes good;
  encodeSensorFrame(sampleFrame(), good);
  SensorFrame out;
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int x = 1; x < 256; ++x) {
      SensorFrameBytes b = good;
      b[i] = static_cast<std::uint8_t>(b[i] ^ x);
      ASSERT_NE(decodeSensorFrame(b.data(), b.size(), out), DecodeError::kNone) << i << " " << x;
    }
  }
}

// Seeded fuzz: random datagrams of random sizes (a quarter of them with a
// valid header, so the CRC check is reached) and random multi-byte
// corruptions of valid frames. The parser never reads out of bounds (the
// sanitizer-free check is that it returns), leaves `out` untouched on
// error, and accepts only what re-encodes to the same bytes.
TEST(robot_frame_protocol, FuzzedDatagramsAreRefusedCleanly) {
  std::mt19937_64 rng(20240607);  // fixed seed
  SensorFrameBytes good;
  encodeSensorFrame(sampleFrame(), good);
  int accepted = 0;
  for (int iteration = 0; iteration < 200000; ++iteration) {
    std::vector<std::uint8_t> data;
    if (iteration % 2 == 0) {
      data.resize(rng() % 160);
      for (auto& byte : data) byte = static_cast<std::uint8_t>(rng());
      if (iteration % 4 == 0 && data.size() >= 8) {
        data.resize(kSensorFrameSize);
        std::memcpy(data.data(), good.data(), 8);
      }
    } else {
      data.assign(good.begin(), good.end());
      const int bytes = 2 + static_cast<int>(rng() % 7);
      for (int k = 0; k < bytes; ++k)
        data[rng() % data.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
    }
    SensorFrame out;
    out.seq = 777;
    const DecodeError e = decodeSensorFrame(data.data(), data.size(), out);
    if (e == DecodeError::kNone) {
      ++accepted;
      SensorFrameBytes again;
      encodeSensorFrame(out, again);
      ASSERT_EQ(std::memcmp(again.data(), data.data(), data.size()), 0);
    } else {
      ASSERT_EQ(out.seq, 777u);
    }
  }
  // Corruptions that cancel out (the same byte flipped back) re-create the
  // valid frame; anything else has a 2^-32 chance per frame to pass.
  EXPECT_LT(accepted, 200);
}

}  // namespace
}  // namespace hoptune::robot
