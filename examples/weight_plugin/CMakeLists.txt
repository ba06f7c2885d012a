# An out-of-tree swicp weight plugin: builds against an installed swicp only.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/swicp/prefix && cmake --build build
#   SWICP_PLUGIN_PATH=$PWD/build/plugins swicp_odometry --sequence SEQ --config verticality.ini --output OUT
cmake_minimum_required(VERSION 3.25)
# C is enabled because Debian's PCL/VTK config (pulled in by swicp's package) needs MPI::MPI_C.
project(swicp_example_verticality_weight LANGUAGES C CXX)

find_package(swicp 0.1 REQUIRED)

swicp_add_weight_plugin(verticality_weight
  SOURCES verticality_weight.cpp
  OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/plugins"
  INSTALL_DESTINATION "${CMAKE_INSTALL_PREFIX}/lib/swicp-example/plugins")
