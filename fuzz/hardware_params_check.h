#pragma once
/// @file
/// What both hardware-file targets check once robot::hardwareParamsFromText()
/// has run: its only documented error is HardwareFileError, and an accepted
/// file written again with hardwareParamsToText() reads back to the same text.

#include <string>
#include <string_view>

#include "fuzz_util.h"
#include "robot/hardware_params.h"

namespace hoptune::fuzz {

inline void checkHardwareText(std::string_view text) {
  robot::HardwareParams hw;
  try {
    hw = robot::hardwareParamsFromText(text, "fuzz-hardware.yaml");
  } catch (const robot::HardwareFileError&) {
    return;
  }
  std::string written;
  try {
    written = robot::hardwareParamsToText(hw);
  } catch (const robot::HardwareFileError& e) {
    finding(std::string("hardwareParamsToText() refuses an accepted file: ") + e.what());
  }
  try {
    if (robot::hardwareParamsToText(robot::hardwareParamsFromText(written, "rewritten")) != written)
      finding("hardwareParamsToText() of an accepted file reads back to a different file");
  } catch (const robot::HardwareFileError& e) {
    finding(std::string("hardwareParamsToText() of an accepted file is refused: ") + e.what());
  }
}

}  // namespace hoptune::fuzz
