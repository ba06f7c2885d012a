# Pipeline overhead per correspondence batch vs one SemanticICP iteration (target: <= 5 %).
add_executable(bench_weighting bench_weighting.cpp)
swicp_target_options(bench_weighting)
target_link_libraries(bench_weighting PRIVATE swicp::weighting swicp::registration benchmark::benchmark)
target_compile_definitions(bench_weighting PRIVATE SWICP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_weighting swicp_plugin_stability swicp_plugin_robust_kernel
                 swicp_plugin_semantic_compatibility swicp_plugin_class_weight swicp_plugin_dynamic_filter
                 swicp_plugin_planarity)
