# The Python module `hoptune` (python/, docs/python.md): found and configured
# here, built by python/CMakeLists.txt, installed by cmake/HoptuneInstall.cmake.
#
# HOPTUNE_PYTHON: AUTO (default) builds it when pybind11, Python 3 with its
# development files and NumPy are all found; ON requires them; OFF skips it.
#
# Which Python: Debian's /usr/bin/python3 when it exists, because Debian's
# pybind11-dev, python3-numpy and python3-pytest belong to it (the python3 on
# PATH may be another, e.g. a pyenv one without NumPy, whose ABI the module
# would not match). -DPython3_EXECUTABLE=... chooses another. The tests run
# pytest with the same interpreter (HOPTUNE_PYTHON_EXECUTABLE).
set(HOPTUNE_PYTHON AUTO CACHE STRING
    "Build the Python module: AUTO (when pybind11, Python 3 and NumPy are found), ON, OFF")
set_property(CACHE HOPTUNE_PYTHON PROPERTY STRINGS AUTO ON OFF)
set(HOPTUNE_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where the module installs, relative to the prefix (Debian's path for /usr)")

set(HOPTUNE_PYTHON_BUILT OFF)
if(NOT HOPTUNE_PYTHON STREQUAL "OFF")
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python of the module and its tests")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
  set(_hoptune_python_missing "")
  if(NOT Python3_Interpreter_FOUND OR NOT Python3_Development.Module_FOUND)
    list(APPEND _hoptune_python_missing "Python 3 development files (python3-dev)")
  endif()
  if(NOT Python3_NumPy_FOUND)
    list(APPEND _hoptune_python_missing "NumPy (python3-numpy)")
  endif()
  if(Python3_FOUND)
    # With Python3 found first, pybind11 uses that interpreter (its
    # FindPython mode) instead of looking for its own.
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND NOT pybind11_FOUND)
    list(APPEND _hoptune_python_missing "pybind11 (pybind11-dev)")
  endif()
  if(_hoptune_python_missing)
    list(JOIN _hoptune_python_missing ", " _hoptune_python_missing)
    set(_hoptune_python_missing
        "not found for ${Python3_EXECUTABLE}: ${_hoptune_python_missing}")
    if(HOPTUNE_PYTHON STREQUAL "ON")
      message(FATAL_ERROR "HOPTUNE_PYTHON is ON, but ${_hoptune_python_missing}")
    endif()
    message(STATUS "hoptune: python module: off (${_hoptune_python_missing}; "
                   ".ci/deps.sh installs Debian's for /usr/bin/python3)")
  else()
    set(HOPTUNE_PYTHON_BUILT ON)
    set(HOPTUNE_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}")
    message(STATUS "hoptune: python module: built for ${Python3_EXECUTABLE} "
                   "${Python3_VERSION} (pybind11 ${pybind11_VERSION}, NumPy ${Python3_NumPy_VERSION}), "
                   "installs into <prefix>/${HOPTUNE_PYTHON_INSTALL_DIR}")
  endif()
else()
  message(STATUS "hoptune: python module: off (HOPTUNE_PYTHON=OFF)")
endif()
