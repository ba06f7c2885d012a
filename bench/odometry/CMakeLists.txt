# A stock PCL scan-to-map odometry (IterativeClosestPointWithNormals) to measure swicp_odometry against
# on the same sequence: scripts/bench_pcl_baseline.sh runs both.
add_executable(pcl_baseline_odometry pcl_baseline_odometry.cpp)
swicp_target_options(pcl_baseline_odometry)
target_link_libraries(pcl_baseline_odometry PRIVATE swicp::io ${PCL_LIBRARIES})
target_include_directories(pcl_baseline_odometry SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
