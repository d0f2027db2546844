// The field record helpers on a toy table: range text and membership for
// every kind of end, lookup, the table checks (each problem they name is
// provoked once) and the reference rows.
#include "common/field.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "common/exact_number.h"

namespace hoptune::common {
namespace {

struct Toy {
  double gain = 0.5;
  double period = 0.001;
  double offset = std::numeric_limits<double>::quiet_NaN();  // filled in elsewhere
};

constexpr std::array<Field<Toy>, 3> kToyFields{{
    {"gain", "A/rad", 0.0, 1.0, &Toy::gain, "A gain."},
    {"period", "s", 0.0, 0.01, &Toy::period, "A period.", Ends::kOpenMin},
    {"offset", "m", -kInfinity, kInfinity, &Toy::offset, "An offset.", Ends::kOpen},
}};

// The toy with its NaN filled in, as a table check sees a filled-in struct.
Toy filledToy() {
  Toy toy;
  toy.offset = 0.25;
  return toy;
}

TEST(common_field, IntervalTextWritesEachKindOfEnd) {
  EXPECT_EQ(intervalText(0, 1, Ends::kClosed, formatExact), "[0, 1]");
  EXPECT_EQ(intervalText(0, 1, Ends::kOpenMin, formatExact), "(0, 1]");
  EXPECT_EQ(intervalText(0, 1, Ends::kOpenMax, formatExact), "[0, 1)");
  EXPECT_EQ(intervalText(-kInfinity, kInfinity, Ends::kOpen, formatExact), "(-inf, inf)");
  // The table's own number format: exact, in the file's notation.
  EXPECT_EQ(intervalText(1e-5, 4e7, Ends::kClosed, formatExact), "[1.0e-05, 40000000]");
  EXPECT_EQ(intervalText(1e-5, 4e7, Ends::kClosed, formatExactPlain), "[1e-05, 40000000]");
  EXPECT_EQ(rangeText(kToyFields[1], formatExact), "(0, 0.01] s");
}

TEST(common_field, InIntervalHonoursEachEndAndRefusesNan) {
  const double below = std::nextafter(0.0, -1.0);
  const double above = std::nextafter(1.0, 2.0);
  EXPECT_TRUE(inInterval(0.0, 0, 1, Ends::kClosed));
  EXPECT_TRUE(inInterval(1.0, 0, 1, Ends::kClosed));
  EXPECT_FALSE(inInterval(below, 0, 1, Ends::kClosed));
  EXPECT_FALSE(inInterval(above, 0, 1, Ends::kClosed));
  EXPECT_FALSE(inInterval(0.0, 0, 1, Ends::kOpenMin));
  EXPECT_TRUE(inInterval(1.0, 0, 1, Ends::kOpenMin));
  EXPECT_TRUE(inInterval(0.0, 0, 1, Ends::kOpenMax));
  EXPECT_FALSE(inInterval(1.0, 0, 1, Ends::kOpenMax));
  EXPECT_FALSE(inInterval(std::nan(""), 0, 1, Ends::kClosed));
  // Unbounded open ends take every finite number and refuse the infinities.
  EXPECT_TRUE(inInterval(1e308, -kInfinity, kInfinity, Ends::kOpen));
  EXPECT_FALSE(inInterval(kInfinity, -kInfinity, kInfinity, Ends::kOpen));
  EXPECT_FALSE(inInterval(-kInfinity, -kInfinity, kInfinity, Ends::kOpen));
  EXPECT_FALSE(inInterval(std::nan(""), -kInfinity, kInfinity, Ends::kOpen));
}

TEST(common_field, NearestOutsideIsAnOpenEndOrTheNextDoubleBeyondAClosedOne) {
  using Pair = std::array<double, 2>;
  EXPECT_EQ(nearestOutside(0, 1, Ends::kClosed),
            (Pair{std::nextafter(0.0, -1.0), std::nextafter(1.0, 2.0)}));
  EXPECT_EQ(nearestOutside(0, 1, Ends::kOpen), (Pair{0.0, 1.0}));
  EXPECT_EQ(nearestOutside(kToyFields[1]), (Pair{0.0, std::nextafter(0.01, 1.0)}));
  EXPECT_EQ(nearestOutside(kToyFields[2]), (Pair{-kInfinity, kInfinity}));
  for (const Field<Toy>& field : kToyFields) {
    for (const double value : nearestOutside(field)) {
      EXPECT_FALSE(inRange(field, value)) << field.key << " " << value;
    }
  }
}

TEST(common_field, MakersGiveUnboundedOpenRanges) {
  constexpr Field<Toy> finite = anyFinite("offset", "m", &Toy::offset, "Any.");
  constexpr Field<Toy> positive_gain = positive("gain", "A/rad", &Toy::gain, "Positive.");
  EXPECT_EQ(rangeText(finite, formatExact), "(-inf, inf) m");
  EXPECT_EQ(rangeText(positive_gain, formatExact), "(0, inf) A/rad");
  EXPECT_EQ(positive_gain.member, &Toy::gain);
}

TEST(common_field, FindsByKeyAndReportsTheFirstValueOutOfRange) {
  EXPECT_EQ(findField(kToyFields, "period"), &kToyFields[1]);
  EXPECT_EQ(findField(kToyFields, "perio"), nullptr);
  Toy toy = filledToy();
  EXPECT_EQ(firstOutOfRange(kToyFields, toy), nullptr);
  toy.period = 0.0;  // the open end
  toy.offset = std::nan("");
  EXPECT_EQ(firstOutOfRange(kToyFields, toy), &kToyFields[1]);
  EXPECT_EQ(firstOutOfRange(kToyFields, Toy{}), &kToyFields[2]);  // NaN default
}

TEST(common_field, ASoundTableHasNoProblems) {
  EXPECT_EQ(fieldTableProblems(kToyFields, filledToy(), formatExact), std::vector<std::string>{});
}

TEST(common_field, EachProblemOfATableIsNamed) {
  const std::array<Field<Toy>, 5> broken{{
      {"gain", "", 1.0, 0.0, &Toy::gain, ""},                       // no unit or doc, min > max
      {"gain", "s", 0.0, 1.0, &Toy::period, "Twice."},              // the key again
      {"", "m", 0.0, 0.0, &Toy::offset, "Empty.", Ends::kOpenMin},  // no key, empty range
      {"nan_end", "m", std::nan(""), 1.0, &Toy::offset, "NaN."},    // a NaN end
      {"offset", "m", 0.0, 0.1, &Toy::offset, "Same member."},      // the member again
  }};
  const std::vector<std::string> expected = {
      "gain: empty unit",
      "gain: empty doc",
      "gain: empty range [1, 0]",
      "gain: default 0.5 outside [1, 0]",
      "gain: key given twice",
      "<no key>: empty key",
      "<no key>: empty range (0, 0]",
      "<no key>: default 0.25 outside (0, 0]",
      "nan_end: empty range [nan, 1]",
      "nan_end: default 0.25 outside [nan, 1]",
      "nan_end: same member as ",
      "offset: default 0.25 outside [0, 0.1]",
      "offset: same member as ",
      "offset: same member as nan_end",
  };
  EXPECT_EQ(fieldTableProblems(broken, filledToy(), formatExact), expected);
}

TEST(common_field, ReferenceRowsAndTheirMarkdown) {
  std::vector<ReferenceRow> rows;
  appendReferenceRows(rows, kToyFields, Toy{}, "toy.", formatExact);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].key, "toy.period");
  EXPECT_EQ(rows[1].unit, "s");
  EXPECT_EQ(rows[1].range, "(0, 0.01]");
  EXPECT_EQ(rows[1].default_value, "0.001");
  EXPECT_EQ(rows[1].doc, "A period.");
  EXPECT_EQ(rows[2].default_value, "–");  // NaN: supplied by another file
  rows.push_back({"a|b", "-", "{0, 1}", "0", "Pipes | escaped."});
  EXPECT_EQ(markdownReference(rows),
            "| key | unit | valid range | default | meaning |\n"
            "| --- | --- | --- | --- | --- |\n"
            "| `toy.gain` | A/rad | [0, 1] | 0.5 | A gain. |\n"
            "| `toy.period` | s | (0, 0.01] | 0.001 | A period. |\n"
            "| `toy.offset` | m | (-inf, inf) | – | An offset. |\n"
            "| `a\\|b` | - | {0, 1} | 0 | Pipes \\| escaped. |\n");
}

}  // namespace
}  // namespace hoptune::common
