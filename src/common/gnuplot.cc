#include "common/gnuplot.h"

#include <cstdio>
#include <exception>

#include "common/atomic_file.h"
#include "common/process.h"

namespace hoptune::common {

std::string runGnuplot(const std::string& script, const std::string& dir) {
  if (!programOnPath("gnuplot")) return "gnuplot is not installed (apt-get install gnuplot-nox)";
  const std::string log = (dir.empty() ? "" : dir + "/") + script + ".log";
  // No shell: the script's name goes to gnuplot as one argument.
  if (runProgram({{"gnuplot", script}, dir, log}) != 0) return "gnuplot failed, see " + log;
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
