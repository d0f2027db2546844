#include "common/gnuplot.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <sstream>

#include "common/atomic_file.h"
#include "common/process.h"
#include "common/text.h"

namespace hoptune::common {

std::string runGnuplot(const std::string& script, const std::string& dir) {
  if (!programOnPath("gnuplot")) return "gnuplot is not installed (apt-get install gnuplot-nox)";
  const std::string log = (dir.empty() ? "" : dir + "/") + script + ".log";
  // No shell, and no data on gnuplot's command line: the program is just
  // "gnuplot", and the script (every path and title in it written as an
  // escaped gnuplot string) is its standard input.
  const std::string input = (dir.empty() || script.front() == '/' ? "" : dir + "/") + script;
  if (runProgram({{"gnuplot"}, dir, log, input}) != 0) return "gnuplot failed, see " + log;
  std::remove(log.c_str());
  return "";
}

bool runGnuplotScript(const std::string& script, const std::string& script_path,
                      std::string* error) {
  std::string why;
  try {
    writeFileAtomic(script_path, script);
    why = runGnuplot(script_path);
  } catch (const std::exception& e) {
    why = e.what();
  }
  if (!why.empty()) {
    if (error != nullptr) *error = why;
    return false;
  }
  std::remove(script_path.c_str());
  return true;
}

const std::vector<std::string>& figureExtensions() {
  static const std::vector<std::string> kExtensions = {".dat", ".gp", ".png", ".svg"};
  return kExtensions;
}

std::string figureScript(const Figure& f) {
  const std::string size = std::to_string(f.width) + "," + std::to_string(f.height);
  const std::string font = gnuplotQuoted("Sans," + std::to_string(f.font_size));
  std::ostringstream gp;
  // New-style if blocks only: an old-style `if` is refused inside the
  // bracketed block that loads the script a second time.
  gp << "# " << f.stem << ": written by hoptune. Run `gnuplot " << f.stem
     << ".gp` in this folder to re-make " << f.stem << ".png and " << f.stem << ".svg.\n"
     << "if (!exists(\"hoptune_svg\")) { hoptune_svg = 0 }\n"
     << "if (hoptune_svg) {\n"
     << "  set terminal svg size " << size << " font " << font
     << " dynamic background rgb 'white'\n"
     << "  set output " << gnuplotQuoted(f.stem + ".svg") << "\n"
     << "} else {\n"
     << "  set terminal pngcairo size " << size << " font " << font << "\n"
     << "  set output " << gnuplotQuoted(f.stem + ".png") << "\n"
     << "}\n"
     << f.body << (f.body.empty() || f.body.back() == '\n' ? "" : "\n")
     << "set output\n"
     << "if (!hoptune_svg) { hoptune_svg = 1; reset; load " << gnuplotQuoted(f.stem + ".gp")
     << " }\n";
  return gp.str();
}

void removeFigure(const std::string& dir, const std::string& stem) {
  for (const std::string& ext : figureExtensions())
    std::remove((dir + "/" + stem + ext).c_str());
}

std::string writeFigure(const Figure& f, const std::string& dir) {
  if (f.stem.empty() || f.stem.find('/') != std::string::npos)
    return "a figure's stem must be a plain file name, not '" + f.stem + "'";
  const std::string base = dir + "/" + f.stem;
  for (const char* ext : {".png", ".svg"}) std::remove((base + ext).c_str());
  try {
    makeDirectories(dir);
    if (!f.data.empty()) writeFileAtomic(base + ".dat", f.data);
    writeFileAtomic(base + ".gp", figureScript(f));
  } catch (const std::exception& e) {
    return e.what();
  }
  // gnuplot starts in `dir`, so the script names its files without a path.
  const std::string why = runGnuplot(f.stem + ".gp", dir);
  if (!why.empty()) {
    // gnuplot opens the output before it reads the body: a failed script
    // leaves an empty or partial picture.
    for (const char* ext : {".png", ".svg"}) std::remove((base + ext).c_str());
    return why;
  }
  for (const char* ext : {".png", ".svg"}) {
    struct stat st {};
    if (stat((base + ext).c_str(), &st) != 0 || st.st_size == 0)
      return "gnuplot wrote no " + base + ext;
  }
  return "";
}

bool spansDecades(const std::vector<double>& values, double decades) {
  double lo = INFINITY, hi = 0;
  int n = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    if (v <= 0) return false;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    ++n;
  }
  return n >= 2 && hi > lo * std::pow(10.0, decades);
}

}  // namespace hoptune::common
