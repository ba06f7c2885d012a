# The per-frame odometry pipeline and the sequence runner behind swicp_odometry.
swicp_add_library(odometry
  SOURCES src/config.cpp src/preprocess.cpp src/azimuth_times.cpp src/motion.cpp src/frame_result.cpp src/pipeline.cpp
          src/recovery_search.cpp src/startup_shift.cpp src/scan_scale.cpp src/runner.cpp
          src/pseudo_classes.cpp src/free_space.cpp src/elevation_calibration.cpp
  PUBLIC_LIBS swicp::core swicp::map swicp::io swicp::eval swicp::registration swicp::weighting)
