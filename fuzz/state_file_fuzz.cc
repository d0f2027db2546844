// Fuzz target: the state file (saveStateJson's format), through the path
// based readers, each input written to a scratch file: sim::loadStateJson()
// (checkStateFile() first; documented error StateFileError) into a state of
// the default Kenken model, and readControllerSnapshot() (documented error
// std::runtime_error naming the file).
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz_util.h"
#include "sim/controller_state_json.h"
#include "sim/kenken_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hoptune;
  static fuzz::ScratchFile file(".json");
  static const sim::KenkenModel model{sim::ModelParams{}};
  static const SimTK::State initial = model.defaultState();
  const std::string& path = file.write(data, size);
  SimTK::State s = initial;
  try {
    sim::loadStateJson(model, s, path);
  } catch (const sim::StateFileError&) {
  }
  try {
    sim::readControllerSnapshot(path);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
