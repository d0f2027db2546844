# hoptune_common: small pieces every layer shares and none owns: exact
# (shortest round-trip) numbers, checksums, atomic file writes, starting
# programs without a shell and the one gnuplot runner, table cells and
# quoting, and the JSON number. Standard library, POSIX and nlohmann_json
# (header-only, for json_number.h).
add_library(hoptune_common
  atomic_file.h
  atomic_file.cc
  checksum.h
  checksum.cc
  exact_number.h
  exact_number.cc
  gnuplot.h
  gnuplot.cc
  json_number.h
  process.h
  process.cc
  text.h
  text.cc)
add_library(hoptune::common ALIAS hoptune_common)
hoptune_target_defaults(hoptune_common)
target_include_directories(hoptune_common PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hoptune_common PUBLIC nlohmann_json::nlohmann_json)
