# The `swicp` Python package: a pybind11 extension (_swicp) over the C++ library plus pure-Python
# modules. In the build tree the package is assembled in <build>/python/swicp, so that
# `PYTHONPATH=<build>/python` is all a user needs; `cmake --install` puts it in SWICP_PYTHON_INSTALL_DIR.

# The interpreter must be able to import numpy: the first `python3` on PATH may be a pyenv build without
# it (docs/python.md). Probe candidates in order unless the user chose one with -DPython_EXECUTABLE.
function(swicp_find_numpy_python out)
  if(Python_EXECUTABLE)
    set(${out} "${Python_EXECUTABLE}" PARENT_SCOPE)
    return()
  endif()
  find_program(_path_python3 NAMES python3 NO_CACHE)
  foreach(candidate /usr/bin/python3 ${_path_python3})
    if(EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE status OUTPUT_QUIET ERROR_QUIET)
      if(status EQUAL 0)
        set(${out} "${candidate}" PARENT_SCOPE)
        return()
      endif()
    endif()
  endforeach()
  set(${out} "" PARENT_SCOPE)
endfunction()

swicp_find_numpy_python(_swicp_python)
if(NOT _swicp_python)
  message(WARNING "swicp Python bindings skipped: no python3 that can `import numpy` (install python3-numpy, "
                  "or pass -DPython_EXECUTABLE=...)")
  return()
endif()
set(Python_EXECUTABLE "${_swicp_python}" CACHE FILEPATH "Interpreter the swicp Python package is built and tested for")
find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(WARNING "swicp Python bindings skipped: need python3-dev and pybind11-dev (Python found: ${Python_FOUND}, "
                  "pybind11 found: ${pybind11_FOUND})")
  return()
endif()
message(STATUS "swicp Python bindings for ${Python_EXECUTABLE} (Python ${Python_VERSION}, pybind11 ${pybind11_VERSION})")

set(SWICP_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages"
    CACHE STRING "Where `cmake --install` puts the swicp Python package (relative to the prefix)")
set(_package_dir "${CMAKE_CURRENT_BINARY_DIR}/swicp")

# NO_EXTRAS: no LTO (the swicp libraries it links are not LTO objects; it only made the link slow).
pybind11_add_module(swicp_python MODULE NO_EXTRAS
  src/module.cpp src/errors.cpp src/arrays.cpp src/config.cpp src/weight_callback.cpp src/odometry.cpp
  src/registration.cpp src/datasets.cpp src/metrics.cpp src/sim.cpp src/pseudo_classes.cpp)
swicp_target_options(swicp_python)
target_link_libraries(swicp_python PRIVATE swicp::odometry swicp::sim swicp::eval swicp::io swicp::registration
                                           swicp::weighting swicp::core)
set_target_properties(swicp_python PROPERTIES OUTPUT_NAME _swicp LIBRARY_OUTPUT_DIRECTORY "${_package_dir}")

# The pure-Python modules are copied next to the extension at build time (edits show up on rebuild).
file(GLOB _py_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/swicp/*.py")
set(_py_copies "")
foreach(source IN LISTS _py_sources)
  get_filename_component(name "${source}" NAME)
  add_custom_command(OUTPUT "${_package_dir}/${name}" COMMAND ${CMAKE_COMMAND} -E copy_if_different
                     "${source}" "${_package_dir}/${name}" DEPENDS "${source}" VERBATIM)
  list(APPEND _py_copies "${_package_dir}/${name}")
endforeach()
add_custom_target(swicp_python_files ALL DEPENDS ${_py_copies})
add_dependencies(swicp_python swicp_python_files)

install(TARGETS swicp_python LIBRARY DESTINATION "${SWICP_PYTHON_INSTALL_DIR}/swicp")
install(FILES ${_py_sources} DESTINATION "${SWICP_PYTHON_INSTALL_DIR}/swicp")

if(SWICP_BUILD_TESTS)
  execute_process(COMMAND "${Python_EXECUTABLE}" -c "import pytest" RESULT_VARIABLE _pytest_status
                  OUTPUT_QUIET ERROR_QUIET)
  if(NOT _pytest_status EQUAL 0)
    message(WARNING "swicp Python tests skipped: ${Python_EXECUTABLE} cannot import pytest (python3-pytest)")
    return()
  endif()
  # One ctest test per file so that ctest -j runs them in parallel; the apps are needed by the
  # comparisons against the command-line tools.
  file(GLOB _py_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py")
  foreach(test_file IN LISTS _py_tests)
    get_filename_component(name "${test_file}" NAME_WE)
    add_test(NAME python_${name}
             COMMAND "${Python_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${test_file}"
             WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    set_tests_properties(python_${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};SWICP_APPS_DIR=${CMAKE_BINARY_DIR}/apps;SWICP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
