add_executable(bench_map bench_map.cpp)
swicp_target_options(bench_map)
target_link_libraries(bench_map PRIVATE swicp::map benchmark::benchmark)
target_compile_definitions(bench_map PRIVATE SWICP_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
