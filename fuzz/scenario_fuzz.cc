// Fuzz target: the scenario file reader, sim::loadScenario(). Only a path
// based loader exists, so each input is written to a scratch file first.
// Its only documented error is ScenarioError.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.h"
#include "sim/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hoptune;
  static fuzz::ScratchFile file(".yaml");
  try {
    sim::loadScenario(file.write(data, size));
  } catch (const sim::ScenarioError&) {
  }
  return 0;
}
