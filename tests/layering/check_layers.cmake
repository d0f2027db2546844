# The layering of src/, checked from the includes themselves:
#
#   common ← controller ← robot ← sim ← optimize ← apps
#   common ← parallel ← poincare ← optimize
#
# Each folder may include only the folders listed for it below (and itself).
# Run as `cmake -DSRC=<src folder> -P check_layers.cmake`; it fails naming
# every file and line that includes across a layer the wrong way.
cmake_minimum_required(VERSION 3.22)
if(NOT DEFINED SRC)
  message(FATAL_ERROR "check_layers.cmake: pass -DSRC=<the src folder>")
endif()

get_filename_component(SRC "${SRC}" ABSOLUTE)

set(allowed_common     common)
set(allowed_controller common controller)
set(allowed_robot      common controller robot)
set(allowed_sim        common controller robot sim)
set(allowed_parallel   common parallel)
set(allowed_poincare   common parallel poincare)
set(allowed_optimize   common parallel controller robot sim poincare optimize)
set(layers common parallel controller robot sim poincare optimize)

set(violations "")
file(GLOB_RECURSE sources RELATIVE "${SRC}" "${SRC}/*.h" "${SRC}/*.cc")
foreach(source IN LISTS sources)
  string(REGEX MATCH "^[^/]+" layer "${source}")
  if(NOT layer IN_LIST layers)
    string(APPEND violations "\n  ${source}: folder '${layer}' is not a known layer (${layers})")
    continue()
  endif()
  file(STRINGS "${SRC}/${source}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"[^\"/]+/")
  foreach(line IN LISTS includes)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"/]+)/.*" "\\1" target "${line}")
    if(NOT target IN_LIST allowed_${layer})
      string(APPEND violations "\n  ${source}: ${line}  (${layer} may include only: ${allowed_${layer}})")
    endif()
  endforeach()
endforeach()

if(violations)
  message(FATAL_ERROR "includes against the layering of ${SRC}:${violations}")
endif()
list(LENGTH sources count)
message(STATUS "layering of ${SRC}: ${count} files, every include points down")
