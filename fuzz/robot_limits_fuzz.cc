// Fuzz target: the robot's own limits file, robot::robotLimitsFromText().
// Its only documented error is RobotLimitsError. Property: accepted limits
// written with robotLimitsToText() read back to the same text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "robot/robot_limits.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hoptune;
  robot::HardwareLimits limits;
  try {
    limits = robot::robotLimitsFromText(fuzz::asText(data, size), "fuzz-limits.yaml");
  } catch (const robot::RobotLimitsError&) {
    return 0;
  }
  try {
    const std::string written = robot::robotLimitsToText(limits, "fuzz");
    if (robot::robotLimitsToText(robot::robotLimitsFromText(written, "rewritten"), "fuzz") != written)
      fuzz::finding("robotLimitsToText() of accepted limits reads back to different limits");
  } catch (const robot::RobotLimitsError& e) {
    fuzz::finding(std::string("robotLimitsToText() of accepted limits is refused: ") + e.what());
  }
  return 0;
}
