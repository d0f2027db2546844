#pragma once
/// @file
/// Which Simbody this build links and runs, for `hoptune --version`, `bench`
/// and the records of a study. Debian's libsimbody and the Release build of
/// .ci/simbody.sh give identical results but differ 2-2.7x in speed, so a
/// timing is only meaningful with the library named beside it.

#include <string>

namespace hoptune::sim {

/// The library CMake configured against, e.g. "Simbody 3.7+dfsg-3,
/// CMAKE_BUILD_TYPE=Release (NDEBUG defined), ...; hoptune compiled with
/// NDEBUG, from /var/cache/hoptune/...".
std::string simbodyBuildDescription();

/// The SimTKsimbody shared object loaded into this process, from the dynamic
/// linker (so a library swapped under the binary shows), or "unknown".
std::string simbodyLoadedLibrary();

/// True when this translation unit (and so, by the build's rule, all of
/// hoptune) was compiled with NDEBUG.
bool compiledWithNdebug();

}  // namespace hoptune::sim
