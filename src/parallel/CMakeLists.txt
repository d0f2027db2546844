# hoptune_parallel: one run on several MPI ranks, bit-identical to one
# process (cluster.h): the batch protocol over the MPI C API, with a
# one-process implementation when HOPTUNE_MPI is off; the lossless byte
# codec of its messages; the private output folder of the ranks other than
# 0. Standard library, POSIX, OpenMP and MPI only.
add_library(hoptune_parallel
  byte_codec.h
  byte_codec.cc
  cluster.h
  cluster.cc
  rank_folder.h
  rank_folder.cc)
add_library(hoptune::parallel ALIAS hoptune_parallel)
hoptune_target_defaults(hoptune_parallel)
target_include_directories(hoptune_parallel PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include/hoptune>)
target_link_libraries(hoptune_parallel PUBLIC OpenMP::OpenMP_CXX PRIVATE Threads::Threads)
if(HOPTUNE_MPI_BUILT)
  # The installed package names the MPI library files themselves, so that a
  # consumer (often C++ only, where FindMPI's C component cannot run) need
  # not find MPI: only cluster.cc includes mpi.h.
  target_link_libraries(hoptune_parallel PRIVATE $<BUILD_INTERFACE:MPI::MPI_C>
                                                 $<INSTALL_INTERFACE:${MPI_C_LIBRARIES}>)
  target_compile_definitions(hoptune_parallel PRIVATE HOPTUNE_WITH_MPI=1)
endif()
