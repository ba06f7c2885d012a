# Registration costs on real KITTI geometry, and SemanticICP vs PCL's IterativeClosestPointWithNormals.
add_executable(bench_registration bench_registration.cpp)
swicp_target_options(bench_registration)
target_link_libraries(bench_registration PRIVATE swicp::registration swicp::map benchmark::benchmark)
target_include_directories(bench_registration PRIVATE ${PROJECT_SOURCE_DIR}/test/registration)
target_compile_definitions(bench_registration PRIVATE SWICP_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
