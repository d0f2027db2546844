# The MPI distribution (src/parallel, docs/cluster.md). The codec and the
# one-process batch need no MPI; the command tests run `mpirun` (Open MPI)
# on the built hoptune, oversubscribed on the 2 cores of CI, and are built
# only with HOPTUNE_MPI. Label `mpi`: `ctest -L mpi`.
hoptune_add_test(mpi_codec_test
  SOURCES codec_test.cc
  LIBS hoptune_optimize hoptune_parallel
  LABELS mpi)

if(HOPTUNE_MPI_BUILT)
  # One study, check and poincare run under mpirun against one process,
  # byte for byte; a rank killed mid-study, resumed without MPI.
  hoptune_add_test(mpi_cli_test
    SOURCES mpi_cli_test.cc
    LIBS hoptune_common nlohmann_json::nlohmann_json
    LABELS mpi)
  target_compile_definitions(mpi_cli_test PRIVATE
    HOPTUNE_BINARY="$<TARGET_FILE:hoptune>"
    HOPTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(mpi_cli_test hoptune)
endif()
