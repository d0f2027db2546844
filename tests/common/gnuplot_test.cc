// The figure writer of common/gnuplot.h: one terminal-free body rendered
// into a PNG and an SVG beside the kept script and data, and the rule for a
// log axis.
#include "common/gnuplot.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "common/process.h"

namespace hoptune::common {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string scratch(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "hoptune_figure_" + name + "_" +
                          std::to_string(::getpid());
  EXPECT_TRUE(::mkdir(dir.c_str(), 0700) == 0 || errno == EEXIST) << dir;
  return dir;
}

Figure sample() {
  Figure f;
  f.stem = "probe";
  f.data = "1 1\n2 10\n3 1000\n";
  f.body = "set multiplot layout 2,1\nset xlabel 'k'\nplot 'probe.dat' u 1:2 w lp t 'y'\n"
           "set logscale y\nplot 'probe.dat' u 1:2 w lp t 'y'\nunset multiplot\n";
  f.width = 500;
  f.height = 400;
  return f;
}

TEST(common_gnuplot, FigureScriptHasBothTerminalsAndNamesFilesWithoutAFolder) {
  const std::string gp = figureScript(sample());
  EXPECT_NE(gp.find("set terminal pngcairo size 500,400"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set terminal svg size 500,400"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set output 'probe.png'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set output 'probe.svg'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("load 'probe.gp'"), std::string::npos) << gp;
  EXPECT_NE(gp.find(sample().body), std::string::npos);
}

// End to end with the real gnuplot: all four files, a real PNG and SVG, a
// multiplot body drawn in both passes, and the folder (which holds gnuplot
// and shell syntax) never pasted into the script.
TEST(common_gnuplot, WriteFigureKeepsScriptAndDataAndWritesPngAndSvg) {
  if (!programOnPath("gnuplot")) GTEST_SKIP() << "gnuplot is not installed";
  const std::string dir = scratch("x';touch Y;'");
  const Figure f = sample();
  ASSERT_EQ(writeFigure(f, dir), "");
  for (const std::string& ext : figureExtensions())
    EXPECT_TRUE(std::ifstream(dir + "/probe" + ext).good()) << ext;
  EXPECT_EQ(slurp(dir + "/probe.dat"), f.data);
  EXPECT_EQ(slurp(dir + "/probe.gp"), figureScript(f));
  EXPECT_EQ(slurp(dir + "/probe.png").substr(1, 3), "PNG");
  const std::string svg = slurp(dir + "/probe.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos) << "the SVG was not closed";
  EXPECT_EQ(slurp(dir + "/probe.gp").find(dir), std::string::npos) << "the folder is in the script";
  EXPECT_FALSE(std::ifstream("Y").good());
  removeFigure(dir, "probe");
  for (const std::string& ext : figureExtensions())
    EXPECT_FALSE(std::ifstream(dir + "/probe" + ext).good()) << ext;
}

// A failing body: the reason names the log, and no stale picture is left.
TEST(common_gnuplot, WriteFigureFailureLeavesNoPicture) {
  if (!programOnPath("gnuplot")) GTEST_SKIP() << "gnuplot is not installed";
  const std::string dir = scratch("bad");
  std::ofstream(dir + "/bad.png") << "old picture";
  Figure f;
  f.stem = "bad";
  f.body = "this is not gnuplot\n";
  const std::string why = writeFigure(f, dir);
  EXPECT_NE(why.find("gnuplot failed"), std::string::npos) << why;
  EXPECT_FALSE(std::ifstream(dir + "/bad.png").good());
  EXPECT_TRUE(std::ifstream(dir + "/bad.gp").good()) << "the script is kept to debug";
  f.stem = "../escape";
  EXPECT_NE(writeFigure(f, dir).find("plain file name"), std::string::npos);
}

TEST(common_gnuplot, SpansDecadesWantsPositiveValuesOverMoreThanTheDecades) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(spansDecades({0.87, 6.0, 2300.0}));      // the Poincaré sweep of issue 21
  EXPECT_FALSE(spansDecades({0.87, 6.0, 50.0}));        // under two decades
  EXPECT_TRUE(spansDecades({0.87, 6.0, 50.0}, 1.0));
  EXPECT_FALSE(spansDecades({0.0, 1.0, 1000.0}));       // a log axis cannot show 0
  EXPECT_FALSE(spansDecades({-1.0, 1000.0}));
  EXPECT_TRUE(spansDecades({nan, 1e-3, 1.0}));          // NaN (no value) is skipped
  EXPECT_FALSE(spansDecades({5.0}));
  EXPECT_FALSE(spansDecades({}));
}

}  // namespace
}  // namespace hoptune::common
