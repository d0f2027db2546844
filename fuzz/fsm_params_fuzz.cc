// Fuzz target: the FSM parameter file reader, controller::fsmParamsFromYaml().
// Its only documented error is ParamError. Property: an accepted set written
// with fsmParamsToYaml() reads back and writes the same text again.
#include <cstddef>
#include <cstdint>
#include <string>

#include "controller/fsm_params.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hoptune;
  controller::FsmParams params;
  try {
    params = controller::fsmParamsFromYaml(fuzz::asText(data, size), "fuzz-fsm.yaml");
  } catch (const controller::ParamError&) {
    return 0;
  }
  const std::string written = controller::fsmParamsToYaml(params);
  try {
    const controller::FsmParams again = controller::fsmParamsFromYaml(written, "fuzz-fsm-rewritten.yaml");
    if (controller::fsmParamsToYaml(again) != written)
      fuzz::finding("fsmParamsToYaml() of an accepted set reads back to a different set");
  } catch (const controller::ParamError& e) {
    fuzz::finding(std::string("fsmParamsToYaml() of an accepted set is refused: ") + e.what());
  }
  return 0;
}
