# swicp::SemanticICP from ordinary PCL code, built against an installed swicp.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/swicp/prefix && cmake --build build
#   build/register_pcd source.pcd target.pcd
cmake_minimum_required(VERSION 3.25)
project(swicp_example_pcl_registration LANGUAGES C CXX)  # C: Debian's PCL/VTK config needs MPI::MPI_C

find_package(swicp 0.1 REQUIRED)

add_executable(register_pcd register_pcd.cpp)
target_compile_features(register_pcd PRIVATE cxx_std_20)
target_link_libraries(register_pcd PRIVATE swicp::registration)
