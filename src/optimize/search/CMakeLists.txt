# hoptune_search: a simulator-independent search layer in the normalized box
# [0,1]^n (NLopt local and global methods, SimTK CMA-ES with one batch per
# generation, finite-difference Ipopt refinement). It knows nothing about the
# robot; src/optimize builds studies on it.

# libnlopt-cxx-dev installs its config beside the C library's, both named
# NLoptConfig.cmake; only the nlopt_cxx one has the C++-only algorithms and
# the NLopt::nlopt_cxx target, so point find_package at it.
if(NOT TARGET NLopt::nlopt_cxx)
  find_path(HOPTUNE_NLOPT_CXX_DIR NLoptConfig.cmake
    PATH_SUFFIXES lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx lib/cmake/nlopt_cxx
    DOC "Directory of the nlopt_cxx NLoptConfig.cmake (libnlopt-cxx-dev)")
  find_package(NLopt 2.7 REQUIRED CONFIG PATHS ${HOPTUNE_NLOPT_CXX_DIR} NO_DEFAULT_PATH)
  if(NOT TARGET NLopt::nlopt_cxx)
    message(FATAL_ERROR "NLopt::nlopt_cxx not found; install libnlopt-cxx-dev")
  endif()
endif()

find_package(Threads REQUIRED)

# Ipopt 3.11 has no CMake config.
find_package(PkgConfig REQUIRED)
if(NOT TARGET PkgConfig::IPOPT)
  pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
endif()

add_library(hoptune_search
  algorithms.h
  cmaes_search.cc
  evaluation_ledger.h
  evaluation_ledger.cc
  finite_difference.h
  finite_difference.cc
  ipopt_search.cc
  nlopt_search.cc
  search.h
  search.cc)
add_library(hoptune::search ALIAS hoptune_search)
hoptune_target_defaults(hoptune_search)
target_include_directories(hoptune_search PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include/hoptune>)
target_link_libraries(hoptune_search
  PRIVATE NLopt::nlopt_cxx PkgConfig::IPOPT SimTKmath Threads::Threads)
