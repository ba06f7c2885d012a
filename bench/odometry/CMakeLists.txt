# A stock PCL scan-to-map odometry (IterativeClosestPointWithNormals) to measure swicp_odometry against
# on the same sequence: scripts/bench_pcl_baseline.sh runs both.
add_executable(pcl_baseline_odometry pcl_baseline_odometry.cpp)
swicp_target_options(pcl_baseline_odometry)
target_link_libraries(pcl_baseline_odometry PRIVATE swicp::io ${PCL_LIBRARIES})
target_include_directories(pcl_baseline_odometry SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# Scan subsampling against a plain unordered_set baseline in the same binary.
add_executable(bench_subsample bench_subsample.cpp)
swicp_target_options(bench_subsample)
target_link_libraries(bench_subsample PRIVATE swicp::odometry swicp::io benchmark::benchmark)
target_compile_definitions(bench_subsample PRIVATE SWICP_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
