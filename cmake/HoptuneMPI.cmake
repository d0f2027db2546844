# HOPTUNE_MPI (AUTO, ON, OFF): distribute studies, checks and Poincaré
# batches over MPI ranks (src/parallel/cluster.h, docs/cluster.md). AUTO
# builds it when find_package(MPI COMPONENTS C) finds an MPI library (Debian:
# libopenmpi-dev), ON requires one, OFF builds the one-process
# implementation of the same interface. Only the MPI C API is used.
# Sets HOPTUNE_MPI_BUILT.
set(HOPTUNE_MPI AUTO CACHE STRING "MPI distribution of batches: AUTO, ON or OFF")
set_property(CACHE HOPTUNE_MPI PROPERTY STRINGS AUTO ON OFF)
set(HOPTUNE_MPI_BUILT OFF)
if(NOT HOPTUNE_MPI MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "HOPTUNE_MPI=${HOPTUNE_MPI}: not a valid value; valid: AUTO, ON, OFF")
endif()
if(HOPTUNE_FUZZ)
  # The fuzz targets are single-process parsers: no MPI in that build.
  message(STATUS "hoptune: MPI off in the fuzz build (HOPTUNE_FUZZ)")
elseif(NOT HOPTUNE_MPI STREQUAL "OFF")
  # FindMPI's C component needs the C compiler (the project is C++ only);
  # hoptune's own code stays C++ calling the C API.
  enable_language(C)
  if(HOPTUNE_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS C)
  else()
    find_package(MPI QUIET COMPONENTS C)
  endif()
  if(MPI_C_FOUND)
    set(HOPTUNE_MPI_BUILT ON)
    message(STATUS "hoptune: MPI ${MPI_C_VERSION} found: mpirun -np N hoptune ... distributes batches (HOPTUNE_MPI=${HOPTUNE_MPI})")
  else()
    message(STATUS "hoptune: MPI not found: one process only (install libopenmpi-dev, or HOPTUNE_MPI=ON to require it)")
  endif()
else()
  message(STATUS "hoptune: MPI off (HOPTUNE_MPI=OFF): one process only")
endif()
