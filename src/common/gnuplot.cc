#include "common/gnuplot.h"

#include <cstdio>
#include <exception>

#include "common/atomic_file.h"
#include "common/process.h"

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

}  // namespace hoptune::common
