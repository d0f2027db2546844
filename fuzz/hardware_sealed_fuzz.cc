// Fuzz target: the hardware parameter file past its checksum. The input is
// the body of a file: a final "checksum: " line, if any, is dropped, a
// newline ends the body, and the line `checksum: "<hardwareChecksum(body)>"`
// is appended, so every mutation reaches the parser behind the checksum.
#include <cstddef>
#include <cstdint>
#include <string>

#include "hardware_params_check.h"

namespace {

// The input without a final line that starts with "checksum: ", ending in '\n'.
std::string bodyOf(std::string text) {
  std::string::size_type end = text.size();
  if (end > 0 && text[end - 1] == '\n') --end;
  const std::string::size_type nl = end == 0 ? std::string::npos : text.rfind('\n', end - 1);
  const std::string::size_type start = nl == std::string::npos ? 0 : nl + 1;
  if (text.compare(start, 10, "checksum: ") == 0) text.resize(start);
  if (!text.empty() && text.back() != '\n') text += '\n';
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hoptune;
  const std::string body = bodyOf(fuzz::asText(data, size));
  fuzz::checkHardwareText(body + "checksum: \"" + robot::hardwareChecksum(body) + "\"\n");
  return 0;
}
