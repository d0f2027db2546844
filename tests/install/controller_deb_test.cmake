# The hoptune-controller .deb (cmake/HoptuneInstall.cmake, docs/install.md):
#   cmake -DSETTINGS=<install_test_settings.cmake> -DHOPTUNE_BINARY=<hoptune>
#         -P controller_deb_test.cmake
# 1. cpack -G DEB makes exactly one package, hoptune-controller_*.deb;
# 2. its Depends names no library of the simulator or the optimizer, and
#    nothing but what the binary links;
# 3. it holds /usr/bin/hoptune-controller and its docs, nothing else (no
#    library, header or CMake file);
# 4. unpacked into an empty root (dpkg-deb -x, nothing is installed), the
#    binary prints its --help and checks a hardware file that `hoptune
#    export` wrote;
# 5. every shared library it needs (ELF NEEDED and its interpreter) belongs to
#    a package in Depends or to an Essential one (dpkg -S), so a system with
#    just Depends installed runs it;
# 6. apt-get resolves Depends on this system (a simulation, apt-get -s).
cmake_minimum_required(VERSION 3.22)
include(${SETTINGS})

set(work ${WORK_DIR}/controller-deb)
file(REMOVE_RECURSE ${work})
file(MAKE_DIRECTORY ${work})

function(run out_var)
  cmake_parse_arguments(ARG "" "WHAT" "COMMAND" ${ARGN})
  execute_process(COMMAND ${ARG_COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${ARG_WHAT} failed (${rc}):\n${out}${err}")
  endif()
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

# The CPack of the CMake running this script; dpkg-dev's and binutils' tools.
get_filename_component(cmake_bin ${CMAKE_COMMAND} DIRECTORY)
find_program(cpack_path cpack HINTS ${cmake_bin} NO_DEFAULT_PATH)
find_program(cpack_path cpack REQUIRED)
find_program(dpkg_deb_path dpkg-deb REQUIRED)
find_program(dpkg_path dpkg REQUIRED)
find_program(dpkg_query_path dpkg-query REQUIRED)
find_program(readelf_path readelf REQUIRED)
find_program(ldd_path ldd REQUIRED)

# 1. The package.
run(out WHAT "cpack -G DEB" COMMAND ${cpack_path} -G DEB --config ${CPACK_CONFIG} -B ${work})
file(GLOB debs ${work}/*.deb)
list(LENGTH debs count)
if(NOT count EQUAL 1 OR NOT debs MATCHES "/hoptune-controller_[^/]*\\.deb$")
  message(FATAL_ERROR "expected one hoptune-controller_*.deb, got: ${debs}")
endif()
set(deb ${debs})
run(info WHAT "dpkg-deb -I" COMMAND ${dpkg_deb_path} -I ${deb})
message("${deb}\n${info}")

# 2. Depends.
run(package WHAT "dpkg-deb -f" COMMAND ${dpkg_deb_path} -f ${deb} Package)
run(depends WHAT "dpkg-deb -f" COMMAND ${dpkg_deb_path} -f ${deb} Depends)
string(STRIP "${package}" package)
string(STRIP "${depends}" depends)
if(NOT package STREQUAL "hoptune-controller")
  message(FATAL_ERROR "Package: '${package}', expected hoptune-controller")
endif()
if(depends MATCHES "(simbody|simtk|nlopt|ipopt|gomp|omp|pagmo|tbb|eigen|blas|lapack|mumps|gfortran|hoptune)")
  message(FATAL_ERROR "Depends names a library hoptune-controller must not need (${CMAKE_MATCH_1}): ${depends}")
endif()
if(NOT depends MATCHES "libyaml-cpp")
  message(FATAL_ERROR "Depends lacks yaml-cpp, which hoptune-controller links: ${depends}")
endif()
# Package names alone, without versions or alternatives' bars.
string(REGEX REPLACE "\\([^)]*\\)" "" depends_names "${depends}")
string(REGEX REPLACE "[ ]*[,|][ ]*" ";" depends_names "${depends_names}")
string(STRIP "${depends_names}" depends_names)

# 3. Contents.
run(contents WHAT "dpkg-deb -c" COMMAND ${dpkg_deb_path} -c ${deb})
message("${contents}")
string(REGEX REPLACE "\n$" "" contents "${contents}")
string(REPLACE "\n" ";" lines "${contents}")
set(has_binary FALSE)
foreach(line IN LISTS lines)
  string(REGEX REPLACE "^.* \\./" "/" path "${line}")
  if(line MATCHES "^d")
    if(NOT path MATCHES "^/usr/(bin/|share/|share/doc/|share/doc/hoptune-controller/)?$")
      message(FATAL_ERROR "unexpected directory in the package: ${path}")
    endif()
  elseif(path STREQUAL "/usr/bin/hoptune-controller")
    set(has_binary TRUE)
  elseif(NOT path MATCHES "^/usr/share/doc/hoptune-controller/[^/]+$")
    message(FATAL_ERROR "unexpected file in the package: ${path}")
  endif()
endforeach()
if(NOT has_binary)
  message(FATAL_ERROR "the package lacks /usr/bin/hoptune-controller")
endif()

# 4. Unpacked into an empty root, it runs.
set(root ${work}/root)
run(out WHAT "dpkg-deb -x" COMMAND ${dpkg_deb_path} -x ${deb} ${root})
set(binary ${root}/usr/bin/hoptune-controller)
run(help WHAT "hoptune-controller --help" COMMAND ${binary} --help)
if(NOT help MATCHES "usage:" OR NOT help MATCHES "--params HWFILE")
  message(FATAL_ERROR "hoptune-controller --help printed no usage:\n${help}")
endif()
set(hardware ${work}/hardware.yaml)
run(out WHAT "hoptune export" COMMAND ${HOPTUNE_BINARY} export
    --params ${SOURCE_DIR}/studies/fsm_baseline.yaml --git-revision deb-test --out ${hardware})
run(check WHAT "the unpacked hoptune-controller --check" COMMAND ${binary} --params ${hardware} --check)
message("unpacked binary: --help and --check of an exported hardware file ran")

# 5. What it needs at run time, each from a package in Depends (or Essential).
run(dynamic WHAT "readelf -d" COMMAND ${readelf_path} -d ${binary})
run(headers WHAT "readelf -l" COMMAND ${readelf_path} -l ${binary})
string(REGEX MATCHALL "\\(NEEDED\\)[^\n]*\\[[^]\n]+\\]" needed_lines "${dynamic}")
string(REGEX MATCHALL "\\(R(UN)?PATH\\)" rpath "${dynamic}")
if(rpath)
  message(FATAL_ERROR "hoptune-controller carries a run path:\n${dynamic}")
endif()
set(needed "")
foreach(line IN LISTS needed_lines)
  string(REGEX REPLACE ".*\\[([^]]+)\\]" "\\1" soname "${line}")
  list(APPEND needed ${soname})
endforeach()
if(NOT needed)
  message(FATAL_ERROR "no NEEDED entries found:\n${dynamic}")
endif()
if(needed MATCHES "(SimTK|nlopt|ipopt|gomp|pagmo|tbb)")
  message(FATAL_ERROR "hoptune-controller links ${CMAKE_MATCH_1}: ${needed}")
endif()
# Where the dynamic loader finds each one (ldd: this system's ld.so.cache).
run(ldd WHAT "ldd" COMMAND ${ldd_path} ${binary})
string(REPLACE "\n" ";" ldd_lines "${ldd}")
set(paths "")
foreach(soname IN LISTS needed)
  set(found "")
  foreach(line IN LISTS ldd_lines)
    if(line MATCHES "^[ \t]*([^ \t]+) => ([^ \t]+)" AND CMAKE_MATCH_1 STREQUAL soname)
      set(found "${CMAKE_MATCH_2}")
    endif()
  endforeach()
  if(NOT found OR found STREQUAL "not")
    message(FATAL_ERROR "${soname} is not found by the dynamic loader:\n${ldd}")
  endif()
  list(APPEND paths "${soname}=${found}")
endforeach()
string(REGEX MATCH "Requesting program interpreter: ([^]]+)\\]" m "${headers}")
if(CMAKE_MATCH_1)
  list(APPEND paths "interpreter=${CMAKE_MATCH_1}")
endif()
foreach(entry IN LISTS paths)
  string(REGEX REPLACE "^([^=]+)=(.*)$" "\\1" what "${entry}")
  string(REGEX REPLACE "^([^=]+)=(.*)$" "\\2" path "${entry}")
  # dpkg knows a file by the path its package ships; with merged /usr the
  # loader may report it under /lib or under /usr/lib.
  get_filename_component(real "${path}" REALPATH)
  set(candidates "${path}" "${real}")
  foreach(p "${path}" "${real}")
    if(p MATCHES "^/usr(/.*)$")
      list(APPEND candidates "${CMAKE_MATCH_1}")
    else()
      list(APPEND candidates "/usr${p}")
    endif()
  endforeach()
  set(owner "")
  foreach(p IN LISTS candidates)
    execute_process(COMMAND ${dpkg_path} -S "${p}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_QUIET)
    if(rc EQUAL 0)
      string(REGEX REPLACE "^([^:,]+).*" "\\1" owner "${out}")
      string(STRIP "${owner}" owner)
      break()
    endif()
  endforeach()
  if(NOT owner)
    message(FATAL_ERROR "${what} (${path}) belongs to no installed package (dpkg -S)")
  endif()
  execute_process(COMMAND ${dpkg_query_path} -W -f=\${Essential} ${owner}
    OUTPUT_VARIABLE essential ERROR_QUIET)
  if(owner IN_LIST depends_names)
    message("${what}: ${path} from ${owner}, in Depends")
  elseif(essential STREQUAL "yes")
    message("${what}: ${path} from ${owner}, Essential")
  else()
    message(FATAL_ERROR "${what} (${path}) comes from ${owner}, which is neither in Depends (${depends}) nor Essential")
  endif()
endforeach()

# 6. apt resolves Depends here, without installing anything.
find_program(apt_get_path apt-get)
if(apt_get_path)
  run(sim WHAT "apt-get -s install ${deb}" COMMAND ${apt_get_path} -s install ${deb})
  string(REGEX MATCHALL "Inst [^\n]*" inst "${sim}")
  message("apt-get -s: ${inst}")
endif()

message("hoptune-controller package ok: Depends: ${depends}")
