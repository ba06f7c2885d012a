swicp_add_library(io
  SOURCES src/binary_file.cpp src/scan_io.cpp src/poses.cpp src/text_lines.cpp src/sequence.cpp src/pcd_scan.cpp src/line_appender.cpp
  PUBLIC_LIBS swicp::core)
