// Fuzz target: the study file reader, optimize::parseStudy(). Its only
// documented error is StudyError. The study names a model and a start file;
// the resolver maps a relative path without ".." into the source tree (so
// the committed models and start sets load) and anything else to a path
// that does not exist, so that no input reads files outside the tree.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_util.h"
#include "optimize/study.h"

namespace {

std::string sourceDir() {
  const char* dir = std::getenv("HOPTUNE_SOURCE_DIR");
  return dir && *dir ? dir : HOPTUNE_FUZZ_SOURCE_DIR;
}

std::string resolveInTree(const std::string& path) {
  static const std::string root = sourceDir();
  const bool inside = !path.empty() && path.front() != '/' && path.find("..") == std::string::npos &&
                      path.find('\0') == std::string::npos;
  return inside ? root + "/" + path : root + "/fuzz/no-such-file";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hoptune;
  try {
    optimize::parseStudy(fuzz::asText(data, size), "fuzz-study.yaml", resolveInTree);
  } catch (const optimize::StudyError&) {
  }
  return 0;
}
