add_executable(bench_sim bench_sim.cpp)
swicp_target_options(bench_sim)
target_link_libraries(bench_sim PRIVATE swicp::sim benchmark::benchmark)
