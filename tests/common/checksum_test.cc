// The two hashes against their published check values.
#include "common/checksum.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace hoptune::common {
namespace {

// FNV-1a 64 test vectors of the reference implementation (Noll's
// fnv_test.c): "", "a" and "foobar".
TEST(common_checksum, Fnv1a64KnownVectors) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);  // the offset basis
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
}

// The CRC-32 check value of the catalogue of parametrised CRCs
// (CRC-32/ISO-HDLC): CRC("123456789") = 0xCBF43926; the empty input gives 0.
TEST(common_checksum, Crc32CheckValue) {
  const std::string text = "123456789";
  EXPECT_EQ(crc32(text.data(), text.size()), 0xCBF43926u);
  EXPECT_EQ(crc32(text.data(), 0), 0u);
}

TEST(common_checksum, Crc32DetectsEverySingleByteChange) {
  std::string text = "hoptune sensor frame";
  const std::uint32_t reference = crc32(text.data(), text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    for (int x = 1; x < 256; ++x) {
      std::string changed = text;
      changed[i] = static_cast<char>(changed[i] ^ x);
      ASSERT_NE(crc32(changed.data(), changed.size()), reference) << i << " " << x;
    }
  }
}

TEST(common_checksum, HexHasSixteenLowercaseDigits) {
  EXPECT_EQ(toHex64(0), "0000000000000000");
  EXPECT_EQ(toHex64(0xcbf29ce484222325ull), "cbf29ce484222325");
  EXPECT_EQ(toHex64(~0ull), "ffffffffffffffff");
}

}  // namespace
}  // namespace hoptune::common
