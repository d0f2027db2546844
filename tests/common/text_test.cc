// Table cells, YAML and gnuplot quoting, the JSON number, and the gnuplot
// runner's refusals.
#include "common/text.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/gnuplot.h"
#include "common/json_number.h"

namespace hoptune::common {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(common_text, TableNumberPrintsADashForWhatDoesNotExist) {
  EXPECT_EQ(tableNumber(0.7634), "0.7634");
  EXPECT_EQ(tableNumber(1.25, "%.2f"), "1.25");
  EXPECT_EQ(tableNumber(kNaN), "–");
  EXPECT_EQ(tableNumber(-kInf, "%.2f"), "–");
}

TEST(common_text, YamlQuotedReadsBackAsItself) {
  for (const std::string s : {"plain", "a \"quoted\" word", "back\\slash", "two\nlines",
                              "tab\there", "colon: and # hash", ""}) {
    const YAML::Node node = YAML::Load("key: " + yamlQuoted(s));
    EXPECT_EQ(node["key"].as<std::string>(), s) << yamlQuoted(s);
  }
}

TEST(common_text, GnuplotQuotedDoublesTheQuote) {
  EXPECT_EQ(gnuplotQuoted("states.png"), "'states.png'");
  EXPECT_EQ(gnuplotQuoted("x'; system \"touch X\"; print '"),
            "'x''; system \"touch X\"; print '''");
}

TEST(common_text, JsonNumberIsNullWhenNotFinite) {
  EXPECT_EQ(jsonNumber(0.5).dump(), "0.5");
  EXPECT_TRUE(jsonNumber(kNaN).is_null());
  EXPECT_TRUE(jsonNumber(kInf).is_null());
}

// A script that gnuplot refuses: the runner says so and keeps the log. The
// quoted title of a hostile string stays a title: no file appears.
TEST(common_gnuplot, FailureNamesTheLogAndQuotedDataRunsNothing) {
  const std::string dir = ::testing::TempDir() + "hoptune_gnuplot_" + std::to_string(::getpid());
  ASSERT_EQ(::mkdir(dir.c_str(), 0700) == 0 || errno == EEXIST, true);
  {
    std::ofstream bad(dir + "/bad.gp");
    bad << "this is not gnuplot\n";
  }
  const std::string error = runGnuplot("bad.gp", dir);
  if (error.find("not installed") != std::string::npos) GTEST_SKIP() << error;
  EXPECT_NE(error.find("gnuplot failed, see " + dir + "/bad.gp.log"), std::string::npos) << error;
  {
    std::ofstream ok(dir + "/title.gp");
    ok << "set terminal dumb\nset output '/dev/null'\nset title "
       << gnuplotQuoted("x'; system \"touch " + dir + "/X\"; print '") << "\nplot x\n";
  }
  EXPECT_EQ(runGnuplot("title.gp", dir), "");
  std::ifstream x(dir + "/X");
  EXPECT_FALSE(x.good()) << "the title ran a command";
}

}  // namespace
}  // namespace hoptune::common
