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
