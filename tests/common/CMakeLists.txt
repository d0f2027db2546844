# Tests of src/common, one executable per source file, suites named
# common_<file> for `ctest -R common`. They link hoptune_common alone.
hoptune_add_test(common_checksum_test
  SOURCES checksum_test.cc
  LIBS hoptune_common)
hoptune_add_test(common_exact_number_test
  SOURCES exact_number_test.cc
  LIBS hoptune_common)
hoptune_add_test(common_atomic_file_test
  SOURCES atomic_file_test.cc
  LIBS hoptune_common)
hoptune_add_test(common_process_test
  SOURCES process_test.cc
  LIBS hoptune_common)
hoptune_add_test(common_text_test
  SOURCES text_test.cc
  LIBS hoptune_common)
hoptune_add_test(common_yaml_reader_test
  SOURCES yaml_reader_test.cc
  LIBS hoptune_common)
hoptune_add_test(common_field_test
  SOURCES field_test.cc
  LIBS hoptune_common)
hoptune_add_test(common_gnuplot_test
  SOURCES gnuplot_test.cc
  LIBS hoptune_common)
hoptune_add_test(common_progress_test
  SOURCES progress_test.cc
  LIBS hoptune_common)
