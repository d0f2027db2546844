// Table cells, YAML and gnuplot quoting, the JSON number, and the gnuplot
// runner's refusals.
#include "common/text.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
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

TEST(common_text, CsvQuotedDoublesTheQuoteAndKeepsOneLine) {
  EXPECT_EQ(csvQuoted("fell"), "\"fell\"");
  EXPECT_EQ(csvQuoted("say \"no\", twice"), "\"say \"\"no\"\", twice\"");
  EXPECT_EQ(csvQuoted("two\nlines"), "\"two lines\"");
  EXPECT_EQ(csvQuoted(""), "\"\"");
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

TEST(common_text, NumberOrNaNReadsWhatJsonNumberWrote) {
  EXPECT_EQ(numberOrNaN(jsonNumber(0.25)), 0.25);
  EXPECT_TRUE(std::isnan(numberOrNaN(jsonNumber(kNaN))));
  EXPECT_TRUE(std::isnan(numberOrNaN(nlohmann::json("0.5"))));  // text is not a number
  EXPECT_EQ(numberOrNaN(nlohmann::json(3)), 3.0);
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

// Issue 18, finding 1: no data value reaches gnuplot's command line. A
// stand-in `gnuplot` first on PATH records how many arguments it got and
// what it read on stdin: the runner must give it none, and the script
// (whose name holds shell and gnuplot syntax) as its input.
TEST(common_gnuplot, TheScriptIsStandardInputAndTheCommandLineHoldsNoData) {
  const std::string dir =
      ::testing::TempDir() + "hoptune_gnuplot_argv_" + std::to_string(::getpid());
  ASSERT_EQ(::mkdir(dir.c_str(), 0700) == 0 || errno == EEXIST, true);
  {
    std::ofstream fake(dir + "/gnuplot");
    fake << "#!/bin/sh\nprintf '%s\\n' \"$#\" > \"$PWD/argc\"\ncat > \"$PWD/stdin\"\n";
  }
  ASSERT_EQ(::chmod((dir + "/gnuplot").c_str(), 0755), 0);
  const std::string script_name = "p';touch X;'.gp";
  const std::string script = "set title 'probe'\nplot x\n";
  {
    std::ofstream gp(dir + "/" + script_name);
    gp << script;
  }
  const char* old_path = std::getenv("PATH");
  const std::string saved = old_path ? old_path : "";
  ASSERT_EQ(::setenv("PATH", (dir + ":" + saved).c_str(), 1), 0);
  const std::string error = runGnuplot(script_name, dir);
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_EQ(error, "");
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(slurp(dir + "/argc"), "0\n") << "gnuplot got arguments";
  EXPECT_EQ(slurp(dir + "/stdin"), script);
  EXPECT_FALSE(std::ifstream(dir + "/X").good());
}

}  // namespace
}  // namespace hoptune::common
