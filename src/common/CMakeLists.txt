# hoptune_common: small pieces every layer shares and none owns: exact
# (shortest round-trip) numbers, checksums, atomic file writes and starting
# programs without a shell. Standard library and POSIX only.
add_library(hoptune_common
  atomic_file.h
  atomic_file.cc
  checksum.h
  checksum.cc
  exact_number.h
  exact_number.cc
  process.h
  process.cc)
add_library(hoptune::common ALIAS hoptune_common)
hoptune_target_defaults(hoptune_common)
target_include_directories(hoptune_common PUBLIC ${PROJECT_SOURCE_DIR}/src)
