#include "sim/build_info.h"

#include <dlfcn.h>

#include <Simbody.h>

#ifndef HOPTUNE_SIMBODY_DESCRIPTION
#define HOPTUNE_SIMBODY_DESCRIPTION "unknown (built outside hoptune's CMake)"
#endif

namespace hoptune::sim {

std::string simbodyBuildDescription() { return HOPTUNE_SIMBODY_DESCRIPTION; }

std::string simbodyLoadedLibrary() {
  // Any function defined in libSimTKsimbody: the object that holds it is the
  // library in use.
  Dl_info info{};
  const void* symbol =
      reinterpret_cast<const void*>(&SimTK::SimbodyMatterSubsystem::calcSystemMass);
  if (dladdr(symbol, &info) != 0 && info.dli_fname != nullptr) return info.dli_fname;
  return "unknown";
}

bool compiledWithNdebug() {
#ifdef NDEBUG
  return true;
#else
  return false;
#endif
}

}  // namespace hoptune::sim
