// Exact decimal text: every double reads back bit for bit.
#include "common/exact_number.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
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

TEST(common_exact_number, PlainAndGFormsRoundTripInTheirNotation) {
  // Plain digits inside [1e-3, 1e9), to_chars' shortest form outside.
  EXPECT_EQ(formatExactPlain(14000000.0), "14000000");
  EXPECT_EQ(formatExactPlain(0.0025), "0.0025");
  EXPECT_EQ(formatExactPlain(1e-5), "1e-05");
  EXPECT_EQ(formatExactPlain(2.5e9), "2.5e+09");
  // Whole numbers plain; otherwise %g at the fewest round-trip digits.
  EXPECT_EQ(formatExactG(128.0), "128");
  EXPECT_EQ(formatExactG(0.05), "0.05");
  EXPECT_EQ(formatExactG(1e-9), "1e-09");
  EXPECT_EQ(formatExactG(1e20), "1e+20");
  for (const double v : {0.1, 1.0 / 3.0, -2.718281828459045, 6.02214076e23, 5e-324}) {
    EXPECT_EQ(std::strtod(formatExactPlain(v).c_str(), nullptr), v) << v;
    EXPECT_EQ(std::strtod(formatExactG(v).c_str(), nullptr), v) << v;
  }
}

}  // namespace
}  // namespace hoptune::common
