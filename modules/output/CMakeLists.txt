# What swicp_odometry writes into its output folder: poses, frames.csv, map.pcd, metrics.json and the
# trajectory plot, as an observer of the odometry runner (which itself writes and prints nothing).
swicp_add_library(output
  SOURCES src/frames_csv.cpp src/map_pcd.cpp src/output_folder.cpp
  PUBLIC_LIBS swicp::odometry swicp::eval swicp::io)
