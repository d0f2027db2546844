# hoptune_python: the compiled part of the Python module, _hoptune, beside
# the package's pure-Python half (hoptune/__init__.py) in
# <build>/python/hoptune, so that PYTHONPATH=<build>/python imports the
# module from the build tree (tests/python/). cmake/HoptunePython.cmake found
# the interpreter and pybind11.
# NO_EXTRAS: no link-time optimization of the whole library set, which
# would double the link time; the libraries are optimized as they are.
pybind11_add_module(hoptune_python MODULE NO_EXTRAS hoptune_module.cc)
hoptune_target_defaults(hoptune_python)
set_target_properties(hoptune_python PROPERTIES
  OUTPUT_NAME _hoptune
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/hoptune)
target_link_libraries(hoptune_python PRIVATE hoptune_optimize hoptune_sim yaml-cpp)
target_compile_definitions(hoptune_python PRIVATE HOPTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HOPTUNE_VERSION="${PROJECT_VERSION}")
configure_file(hoptune/__init__.py ${PROJECT_BINARY_DIR}/python/hoptune/__init__.py COPYONLY)

# A shared module can only hold position-independent code, so the static
# libraries it links are compiled that way (the programs link the same
# objects). -fno-semantic-interposition keeps what -fPIC alone would cost
# them: with it, GCC may again inline and optimize across the libraries'
# own global functions, which nothing interposes (they are linked
# statically).
foreach(_lib common parallel controller robot sim poincare search optimize)
  set_target_properties(hoptune_${_lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(hoptune_${_lib} PRIVATE -fno-semantic-interposition)
endforeach()
