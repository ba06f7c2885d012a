cmake_minimum_required(VERSION 3.25)
# C is enabled only because Debian's PCL config pulls in VTK, whose VTK::mpi target needs MPI::MPI_C.
project(swicp VERSION 0.1.0 DESCRIPTION "Semantic-weighted ICP LiDAR odometry" LANGUAGES C CXX)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(SwicpOptions)

option(SWICP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SWICP_BUILD_BENCHMARKS "Build the Google Benchmark harness" ON)
option(SWICP_FUZZ "Build the libFuzzer targets in fuzz/ (clang only, see scripts/fuzz.sh)" OFF)

find_package(MPI COMPONENTS C QUIET)
find_package(PCL 1.12 REQUIRED COMPONENTS common io kdtree search filters features registration)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(Threads REQUIRED)

# Where built-in plugins land, so that the build tree works without installing.
set(SWICP_BUILD_PLUGIN_DIR "${CMAKE_BINARY_DIR}/plugins")
set(SWICP_INSTALL_PLUGIN_DIR "${CMAKE_INSTALL_LIBDIR}/swicp/plugins")
set(SWICP_INSTALL_CONFIG_DIR "${CMAKE_INSTALL_DATADIR}/swicp/configs")

add_subdirectory(modules)
add_subdirectory(plugins)
add_subdirectory(apps)
if(SWICP_FUZZ)
  add_subdirectory(fuzz)
endif()

if(SWICP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
  add_subdirectory(test)
endif()

# Python bindings (python/, docs/python.md). Not under the sanitizers: an ASan-instrumented extension
# cannot be loaded into the uninstrumented interpreter.
option(SWICP_BUILD_PYTHON "Build the swicp Python package (pybind11)" ON)
if(SWICP_BUILD_PYTHON AND SWICP_SANITIZE)
  message(STATUS "swicp Python bindings skipped: SWICP_SANITIZE=ON (an ASan extension cannot load into python3)")
elseif(SWICP_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(SWICP_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ skipped")
  endif()
endif()

# --- Installation and the CMake package (find_package(swicp)) -------------------------------------
include(CMakePackageConfigHelpers)
set(SWICP_INSTALL_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/swicp")
install(EXPORT swicpTargets NAMESPACE swicp:: DESTINATION "${SWICP_INSTALL_CMAKE_DIR}")
configure_package_config_file(cmake/swicpConfig.cmake.in "${PROJECT_BINARY_DIR}/swicpConfig.cmake"
                              INSTALL_DESTINATION "${SWICP_INSTALL_CMAKE_DIR}"
                              PATH_VARS SWICP_INSTALL_PLUGIN_DIR SWICP_INSTALL_CONFIG_DIR)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/swicpConfigVersion.cmake" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/swicpConfig.cmake" "${PROJECT_BINARY_DIR}/swicpConfigVersion.cmake"
        DESTINATION "${SWICP_INSTALL_CMAKE_DIR}")
if(EXISTS "${PROJECT_SOURCE_DIR}/cmake/SwicpPlugin.cmake")
  install(FILES cmake/SwicpPlugin.cmake DESTINATION "${SWICP_INSTALL_CMAKE_DIR}")
endif()
install(DIRECTORY configs/ DESTINATION "${SWICP_INSTALL_CONFIG_DIR}")
