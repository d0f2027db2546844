# Installation, the CMake package and the Debian package of hoptune
# (docs/install.md). Included at the end of the top-level CMakeLists.txt, when
# every target exists.
#
# Components:
#   development  the static libraries, their headers (include/hoptune/<folder>/)
#                and the CMake package lib/cmake/hoptune (find_package(hoptune))
#   tools        the `hoptune` program
#   controller   the `hoptune-controller` program for the robot's computer and
#                its protocol document; CPack makes the hoptune-controller .deb
#                of this component alone, with Kenken's robot limits file at
#                the path compiled into the binary (HOPTUNE_ROBOT_LIMITS_FILE)
#   robot_limits config/kenken_robot_limits.yaml as
#                <prefix>/etc/hoptune/robot_limits.yaml
#   python       the Python module `hoptune` (when built, cmake/HoptunePython.cmake)
#                as <prefix>/lib/python3/dist-packages/hoptune, Debian's path
# `cmake --install build --prefix P` installs all of them.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The libraries are static, as the project builds them (no BUILD_SHARED_LIBS):
# the exported targets then carry their private dependencies too, as
# $<LINK_ONLY:...>, and hoptuneConfig.cmake finds those as well.
set(HOPTUNE_EXPORTED_LIBRARIES common parallel controller robot sim poincare search optimize)
set(_hoptune_library_targets "")
foreach(_name IN LISTS HOPTUNE_EXPORTED_LIBRARIES)
  set_target_properties(hoptune_${_name} PROPERTIES EXPORT_NAME ${_name})
  # The one alias src/sim/CMakeLists.txt does not define yet, so that every
  # library is hoptune::<name> in the tree as it is in the package.
  if(NOT TARGET hoptune::${_name})
    add_library(hoptune::${_name} ALIAS hoptune_${_name})
  endif()
  list(APPEND _hoptune_library_targets hoptune_${_name})
endforeach()

# Headers: the targets' INSTALL_INTERFACE is include/hoptune (a literal in each
# src/*/CMakeLists.txt, which runs before GNUInstallDirs is included here), so
# the headers go there whatever CMAKE_INSTALL_INCLUDEDIR says.
set(HOPTUNE_INSTALL_INCLUDEDIR include/hoptune)
set(HOPTUNE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/hoptune)

# simbody#701 (cmake/HoptuneFlags.cmake): code that includes Simbody must be
# compiled with NDEBUG exactly when the Simbody library was, and hoptune's
# libraries were compiled to match the Simbody found here. A consumer of
# hoptune::sim (its headers include Simbody.h) gets the same rule through the
# installed target, in every configuration: NDEBUG defined for a Release
# Simbody, removed (-UNDEBUG, after CMake's own -DNDEBUG) for Debian's.
get_directory_property(_hoptune_defs DIRECTORY ${PROJECT_SOURCE_DIR} COMPILE_DEFINITIONS)
if("HOPTUNE_SIMBODY_NDEBUG=1" IN_LIST _hoptune_defs)
  set(HOPTUNE_INSTALL_SIMBODY_NDEBUG ON)
  target_compile_definitions(hoptune_sim INTERFACE
    $<INSTALL_INTERFACE:NDEBUG> $<INSTALL_INTERFACE:HOPTUNE_SIMBODY_NDEBUG=1>)
else()
  set(HOPTUNE_INSTALL_SIMBODY_NDEBUG OFF)
  target_compile_definitions(hoptune_sim INTERFACE $<INSTALL_INTERFACE:HOPTUNE_SIMBODY_NDEBUG=0>)
  target_compile_options(hoptune_sim INTERFACE $<INSTALL_INTERFACE:-UNDEBUG>)
endif()

install(TARGETS ${_hoptune_library_targets}
  EXPORT hoptuneTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT development)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/
  DESTINATION ${HOPTUNE_INSTALL_INCLUDEDIR}
  COMPONENT development
  FILES_MATCHING PATTERN "*.h")
install(EXPORT hoptuneTargets
  NAMESPACE hoptune::
  FILE hoptuneTargets.cmake
  DESTINATION ${HOPTUNE_INSTALL_CMAKEDIR}
  COMPONENT development)

# What hoptuneConfig.cmake.in needs to find the same dependencies: the
# directories found here are hints only (a consumer may pass its own).
set(HOPTUNE_INSTALL_SIMBODY_DIR "${Simbody_DIR}")
set(HOPTUNE_INSTALL_NLOPT_CXX_DIR "${HOPTUNE_NLOPT_CXX_DIR}")
configure_package_config_file(
  ${CMAKE_CURRENT_LIST_DIR}/hoptuneConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/hoptuneConfig.cmake
  INSTALL_DESTINATION ${HOPTUNE_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the interface.
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/cmake/hoptuneConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/cmake/hoptuneConfig.cmake
  ${PROJECT_BINARY_DIR}/cmake/hoptuneConfigVersion.cmake
  DESTINATION ${HOPTUNE_INSTALL_CMAKEDIR}
  COMPONENT development)

# The programs. `hoptune` keeps the run path of the shared libraries it links
# from outside the build tree (the Simbody of .ci/simbody.sh lives in a cache
# folder, not in a standard prefix); hoptune-controller links only system
# libraries and gets no run path.
set_target_properties(hoptune PROPERTIES INSTALL_RPATH_USE_LINK_PATH ON)
install(TARGETS hoptune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
install(TARGETS hoptune-controller RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT controller)
install(FILES ${PROJECT_SOURCE_DIR}/docs/robot_protocol.md
  DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/hoptune-controller
  COMPONENT controller)

# The Python module: the package folder, its compiled half with the same run
# path rule as `hoptune`. Not in a .deb: the only package CPack makes is the
# robot's (below), and a module built against the Simbody of .ci/simbody.sh
# links a library no Debian package provides.
if(HOPTUNE_PYTHON_BUILT)
  set_target_properties(hoptune_python PROPERTIES INSTALL_RPATH_USE_LINK_PATH ON)
  install(TARGETS hoptune_python
    LIBRARY DESTINATION ${HOPTUNE_PYTHON_INSTALL_DIR}/hoptune COMPONENT python)
  install(FILES ${PROJECT_SOURCE_DIR}/python/hoptune/__init__.py
    DESTINATION ${HOPTUNE_PYTHON_INSTALL_DIR}/hoptune COMPONENT python)
endif()

# The robot's own limits (src/robot/robot_limits.h). A prefix install puts
# them under <prefix>/etc/hoptune, which is the compiled-in default
# HOPTUNE_ROBOT_LIMITS_FILE for the configured prefix (GNUInstallDirs maps
# the prefix /usr to /etc; the rule follows it). The .deb carries them at
# exactly HOPTUNE_ROBOT_LIMITS_FILE, an absolute path, as a conffile: the
# rule is EXCLUDE_FROM_ALL, so only CPack (or an explicit --component
# controller) installs it, and a plain `cmake --install --prefix P` never
# writes outside P.
get_filename_component(_hoptune_limits_dir "${HOPTUNE_ROBOT_LIMITS_FILE}" DIRECTORY)
get_filename_component(_hoptune_limits_name "${HOPTUNE_ROBOT_LIMITS_FILE}" NAME)
if(CMAKE_INSTALL_FULL_SYSCONFDIR STREQUAL "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_SYSCONFDIR}")
  set(_hoptune_prefix_limits_dir ${CMAKE_INSTALL_SYSCONFDIR}/hoptune)
else()
  set(_hoptune_prefix_limits_dir ${CMAKE_INSTALL_FULL_SYSCONFDIR}/hoptune)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/config/kenken_robot_limits.yaml
  DESTINATION ${_hoptune_prefix_limits_dir}
  RENAME robot_limits.yaml
  COMPONENT robot_limits)
install(FILES ${PROJECT_SOURCE_DIR}/config/kenken_robot_limits.yaml
  DESTINATION ${_hoptune_limits_dir}
  RENAME ${_hoptune_limits_name}
  COMPONENT controller
  EXCLUDE_FROM_ALL)
set(_hoptune_conffiles ${PROJECT_BINARY_DIR}/cpack/controller/conffiles)
file(WRITE ${_hoptune_conffiles} "${HOPTUNE_ROBOT_LIMITS_FILE}\n")

# CPack: `cpack -G DEB` in the build folder makes hoptune-controller_<version>_<arch>.deb,
# the controller component alone, for the robot's computer. Its Depends line
# comes from dpkg-shlibdeps (dpkg-dev) on the binary, so it lists exactly the
# shared libraries hoptune-controller links (yaml-cpp, the C and C++ runtimes).
# hoptune's own libraries are linked into the binary statically; built shared,
# they would be missing from the package (tests/install/controller_deb_test.cmake
# fails then).
if(BUILD_SHARED_LIBS)
  message(WARNING "hoptune: BUILD_SHARED_LIBS is ON, but the hoptune-controller .deb "
                  "holds only the binary, not libhoptune_*.so")
endif()
set(CPACK_PACKAGE_NAME hoptune)
set(CPACK_PACKAGE_VENDOR "hoptune")
set(CPACK_PACKAGE_CONTACT "hoptune maintainers <maintainers@users.noreply.hoptune.example>")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_GENERATOR DEB)
set(CPACK_STRIP_FILES ON)
set(CPACK_COMPONENTS_ALL controller)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_COMPONENT_CONTROLLER_DISPLAY_NAME "hoptune-controller")
set(CPACK_COMPONENT_CONTROLLER_DESCRIPTION "Kenken hopping controller for the robot's computer")
# First line: the synopsis; the rest: the extended description. (CPack 3.25
# puts CPACK_PACKAGE_DESCRIPTION_SUMMARY before it when that is set, so it is not.)
set(CPACK_DEBIAN_CONTROLLER_DESCRIPTION "Kenken hopping controller for the robot's computer
hoptune-controller runs the FSM hopping law of Hyon, Emura and Mita on the
robot's computer: it loads a hardware parameter file written by
`hoptune export`, checks it against the robot's own limits file (a
conffile of this package) and serves the frame protocol over UDP, or
replays a recorded sensor log. It holds no simulator and no optimizer.")
set(CPACK_DEBIAN_CONTROLLER_PACKAGE_NAME hoptune-controller)
set(CPACK_DEBIAN_CONTROLLER_PACKAGE_SHLIBDEPS ON)
# dpkg keeps an operator's edits of a conffile on upgrade, and asks.
set(CPACK_DEBIAN_CONTROLLER_PACKAGE_CONTROL_EXTRA ${_hoptune_conffiles})
set(CPACK_DEBIAN_CONTROLLER_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
