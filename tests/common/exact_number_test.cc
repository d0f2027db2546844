// Exact decimal text: every double reads back bit for bit.
#include "common/exact_number.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

namespace hoptune::common {
namespace {

std::uint64_t bitsOf(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

TEST(common_exact_number, RandomBitPatternsRoundTrip) {
  std::mt19937_64 rng(6);  // fixed seed
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t bits = rng();
    double v = 0.0;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isnan(v)) continue;  // NaN payloads are not kept, "nan" is
    const std::string text = formatExact(v);
    ASSERT_LE(text.size(), kExactNumberMaxLength);
    double back = 0.0;
    ASSERT_TRUE(parseExact(text, back)) << text;
    ASSERT_EQ(bitsOf(back), bits) << text;
  }
}

TEST(common_exact_number, ShortestFormsAndSpecialValues) {
  EXPECT_EQ(formatExact(0.0005), "0.0005");
  EXPECT_EQ(formatExact(0.1), "0.1");
  EXPECT_EQ(formatExact(-0.0), "-0");
  EXPECT_EQ(formatExact(1e-05), "1.0e-05");
  EXPECT_EQ(formatExact(2.5e-300), "2.5e-300");
  EXPECT_EQ(formatExact(std::numeric_limits<double>::infinity()), "inf");
  double v = 0.0;
  ASSERT_TRUE(parseExact("nan", v));
  EXPECT_TRUE(std::isnan(v));
  ASSERT_TRUE(parseExact("-inf", v));
  EXPECT_EQ(v, -std::numeric_limits<double>::infinity());
  ASSERT_TRUE(parseExact("+1.5", v));
  EXPECT_EQ(v, 1.5);
}

TEST(common_exact_number, RefusesWhatIsNotOneNumber) {
  double v = 0.0;
  for (const char* bad : {"", "+", "1.5x", " 1", "1 ", "0x1p3", "+-1", "1e", "--1", "1,5"}) {
    EXPECT_FALSE(parseExact(bad, v)) << "'" << bad << "'";
  }
}

TEST(common_exact_number, BufferFormNeverOverflows) {
  char small[4];
  const std::size_t n = formatExact(-1.2345678901234567e-300, small, sizeof small);
  EXPECT_EQ(n, 0u);  // does not fit: empty, still terminated
  EXPECT_EQ(small[0], '\0');
}

}  // namespace
}  // namespace hoptune::common
