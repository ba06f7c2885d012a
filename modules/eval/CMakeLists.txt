swicp_add_library(eval
  SOURCES src/kitti_metric.cpp src/trajectory_error.cpp src/report.cpp src/svg_plot.cpp
  PUBLIC_LIBS swicp::io swicp::core)
