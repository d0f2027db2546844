// Fuzz target: the recorded sensor log, robot::parseSensorLog(). Its only
// documented error is StreamLogError. Property: a parsed log written with
// sensorLogCsv() (with the currents when the rows have them) parses back
// and writes the same text again.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "robot/stream_log.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hoptune;
  std::vector<robot::SensorLogRow> rows;
  try {
    rows = robot::parseSensorLog(fuzz::asText(data, size), "fuzz-sensor.csv");
  } catch (const robot::StreamLogError&) {
    return 0;
  }
  if (rows.empty()) return 0;
  const std::string written = robot::sensorLogCsv(rows, rows.front().has_command);
  try {
    const auto again = robot::parseSensorLog(written, "rewritten");
    if (robot::sensorLogCsv(again, rows.front().has_command) != written)
      fuzz::finding("sensorLogCsv() of a parsed log parses back to a different log");
  } catch (const robot::StreamLogError& e) {
    fuzz::finding(std::string("sensorLogCsv() of a parsed log is refused: ") + e.what());
  }
  return 0;
}
