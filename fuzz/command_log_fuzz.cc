// Fuzz target: the command log, robot::parseCommandLog(). Its only
// documented error is StreamLogError. Property: a parsed log written with
// commandLogCsv() parses back and writes the same text again.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "robot/stream_log.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hoptune;
  std::vector<robot::CommandFrame> commands;
  try {
    commands = robot::parseCommandLog(fuzz::asText(data, size), "fuzz-command.csv");
  } catch (const robot::StreamLogError&) {
    return 0;
  }
  const std::string written = robot::commandLogCsv(commands);
  try {
    if (robot::commandLogCsv(robot::parseCommandLog(written, "rewritten")) != written)
      fuzz::finding("commandLogCsv() of a parsed log parses back to a different log");
  } catch (const robot::StreamLogError& e) {
    fuzz::finding(std::string("commandLogCsv() of a parsed log is refused: ") + e.what());
  }
  return 0;
}
