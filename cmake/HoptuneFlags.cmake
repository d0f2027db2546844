# Build flags shared by every hoptune target.
#
# Release and RelWithDebInfo normally carry -DNDEBUG. Debian's Simbody 3.7 is
# built without it and changes class layout with it (simbody#701), so we strip
# it everywhere and keep only the optimisation flags.
foreach(config RELEASE RELWITHDEBINFO MINSIZEREL)
  string(REGEX REPLACE "(^| )[-/]DNDEBUG( |$)" " "
         CMAKE_CXX_FLAGS_${config} "${CMAKE_CXX_FLAGS_${config}}")
  set(CMAKE_CXX_FLAGS_${config} "${CMAKE_CXX_FLAGS_${config}}" CACHE STRING
      "Flags for ${config} (NDEBUG removed: see cmake/HoptuneFlags.cmake)" FORCE)
endforeach()
add_compile_definitions(EIGEN_NO_DEBUG)

# Per-target warnings, applied through this helper.
function(hoptune_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
                         -Wno-unused-parameter)
endfunction()

# Precompiled headers, for build time only (the code compiled is the same).
# Most of a translation unit's compile time here is parsing Simbody, Eigen,
# nlohmann/json and GoogleTest: 11-17 s of the 13-41 s of a unit, measured
# with -fsyntax-only on 2026-12-17. Each library and the hoptune app
# precompile the heavy headers they use once; the test executables, one unit
# each, reuse one precompiled header per group (tests/CMakeLists.txt).
# HOPTUNE_PCH=OFF builds without them.
option(HOPTUNE_PCH "Use precompiled headers to shorten the build" ON)
set(HOPTUNE_PCH_STD <algorithm> <cmath> <cstdio> <fstream> <functional> <map>
    <memory> <sstream> <stdexcept> <string> <vector>)
function(hoptune_precompile target)
  if(HOPTUNE_PCH)
    target_precompile_headers(${target} PRIVATE ${HOPTUNE_PCH_STD} ${ARGN})
  endif()
endfunction()
