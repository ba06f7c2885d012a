swicp_add_test(test_io
  SOURCES test_scan_io.cpp test_poses.cpp test_sequence.cpp test_real_data.cpp
  LIBS swicp::io)
