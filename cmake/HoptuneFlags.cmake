# Build flags shared by every hoptune target.
#
# NDEBUG must agree with the Simbody library's own build (simbody#701): the
# layout of SimTK::CacheEntryInfo changes with NDEBUG, so code compiled the
# other way round segfaults in realizeTopology(). CMake's configurations do
# not know which Simbody they will meet, so NDEBUG is taken out of every
# configuration's flags and set from the library instead
# (hoptune_simbody_flags() below, after find_package(Simbody)):
#  - Debian's libsimbody is built without NDEBUG: hoptune is compiled
#    without it too (its assert()s stay on);
#  - the Release build of .ci/simbody.sh defines NDEBUG: so does hoptune, in
#    every configuration, Debug included.
# tests/sim/release_smoke_test.cc fails if the two ever disagree.
foreach(config RELEASE RELWITHDEBINFO MINSIZEREL)
  string(REGEX REPLACE "(^| )[-/]DNDEBUG( |$)" " "
         CMAKE_CXX_FLAGS_${config} "${CMAKE_CXX_FLAGS_${config}}")
  set(CMAKE_CXX_FLAGS_${config} "${CMAKE_CXX_FLAGS_${config}}" CACHE STRING
      "Flags for ${config} (NDEBUG removed: see cmake/HoptuneFlags.cmake)" FORCE)
endforeach()
add_compile_definitions(EIGEN_NO_DEBUG)

set(HOPTUNE_SIMBODY_NDEBUG "AUTO" CACHE STRING
    "Was the Simbody library built with NDEBUG? AUTO: yes for the Release build of .ci/simbody.sh (its hoptune-build.txt marker), no for Debian's libsimbody under /usr")
set_property(CACHE HOPTUNE_SIMBODY_NDEBUG PROPERTY STRINGS AUTO ON OFF)
option(HOPTUNE_REQUIRE_RELEASE_SIMBODY
       "Refuse to configure against a Simbody built without NDEBUG (Debian's, 2-2.7x slower)" OFF)

# Call after find_package(Simbody). Sets HOPTUNE_SIMBODY_DESCRIPTION (which
# library, for configure's output, `hoptune --version` and `bench`) and
# defines NDEBUG for every target when the library has it.
function(hoptune_simbody_flags)
  set(marker "${Simbody_ROOT_DIR}/hoptune-build.txt")
  set(ndebug "${HOPTUNE_SIMBODY_NDEBUG}")
  if(ndebug STREQUAL "AUTO")
    if(EXISTS "${marker}")
      set(ndebug ON)
    elseif(Simbody_ROOT_DIR STREQUAL "/usr")
      set(ndebug OFF)
    else()
      message(FATAL_ERROR
        "Simbody at ${Simbody_ROOT_DIR} is neither Debian's (/usr) nor the Release build of "
        ".ci/simbody.sh, so hoptune cannot tell whether it was built with NDEBUG (simbody#701: "
        "the two must agree). Configure with -DHOPTUNE_SIMBODY_NDEBUG=ON or OFF.")
    endif()
  endif()
  if(EXISTS "${marker}")
    file(STRINGS "${marker}" first LIMIT_COUNT 1)
    set(kind "${first}")
  elseif(Simbody_ROOT_DIR STREQUAL "/usr")
    set(kind "Debian libsimbody ${Simbody_VERSION} (built without NDEBUG, debug checks on)")
  else()
    set(kind "Simbody ${Simbody_VERSION}")
  endif()
  if(ndebug)
    set(kind "${kind}, hoptune compiled with NDEBUG")
    add_compile_definitions(NDEBUG HOPTUNE_SIMBODY_NDEBUG=1)
  else()
    set(kind "${kind}, hoptune compiled without NDEBUG")
    add_compile_definitions(HOPTUNE_SIMBODY_NDEBUG=0)
    if(HOPTUNE_REQUIRE_RELEASE_SIMBODY)
      message(FATAL_ERROR
        "HOPTUNE_REQUIRE_RELEASE_SIMBODY is on, but the Simbody found (${Simbody_ROOT_DIR}) was "
        "built without NDEBUG. Build the Release library with .ci/simbody.sh and pass "
        "-DSimbody_DIR=<its prefix>/lib/cmake/simbody (.ci/build.sh does both).")
    endif()
  endif()
  set(HOPTUNE_SIMBODY_DESCRIPTION "${kind}, from ${Simbody_ROOT_DIR}" PARENT_SCOPE)
  message(STATUS "hoptune: Simbody: ${kind}, from ${Simbody_ROOT_DIR}")
endfunction()

# Per-target warnings, applied through this helper.
function(hoptune_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
                         -Wno-unused-parameter)
endfunction()
