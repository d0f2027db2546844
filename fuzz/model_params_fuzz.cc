// Fuzz target: the model file reader, sim::parseModelParams(). Its only
// documented error is ModelParamError; anything else escaping, a crash, UB,
// a leak or a hang is a finding. Property: an accepted model written back
// with toYaml() reads again to the same parameters (same modelHash).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "sim/model_params.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hoptune;
  sim::ModelParams params;
  try {
    params = sim::parseModelParams(fuzz::asText(data, size), "fuzz-model.yaml");
  } catch (const sim::ModelParamError&) {
    return 0;
  }
  const std::string written = sim::toYaml(params);
  try {
    const sim::ModelParams again = sim::parseModelParams(written, "fuzz-model-rewritten.yaml");
    if (sim::modelHash(again) != sim::modelHash(params))
      fuzz::finding("toYaml() of an accepted model reads back to different parameters");
  } catch (const sim::ModelParamError& e) {
    fuzz::finding(std::string("toYaml() of an accepted model is refused: ") + e.what());
  }
  return 0;
}
