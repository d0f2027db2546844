# hoptune_common: small pieces every layer shares and none owns: exact
# (shortest round-trip) numbers, checksums, atomic file writes, starting
# programs without a shell and the one gnuplot runner, table cells and
# quoting, the JSON number, the one strict YAML reader of every input file
# and the field record of parameter tables. Standard library, POSIX,
# nlohmann_json (header-only) and yaml-cpp.
add_library(hoptune_common
  atomic_file.h
  atomic_file.cc
  checksum.h
  checksum.cc
  exact_number.h
  exact_number.cc
  field.h
  field.cc
  gnuplot.h
  gnuplot.cc
  json_number.h
  process.h
  process.cc
  progress.h
  progress.cc
  text.h
  text.cc
  yaml_reader.h
  yaml_reader.cc)
add_library(hoptune::common ALIAS hoptune_common)
hoptune_target_defaults(hoptune_common)
target_include_directories(hoptune_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include/hoptune>)
target_link_libraries(hoptune_common PUBLIC nlohmann_json::nlohmann_json yaml-cpp)
