swicp_add_test(test_registration
  SOURCES test_point_to_plane.cpp test_stock_icp.cpp test_correspondences.cpp test_semantic_icp.cpp test_kitti.cpp
  LIBS swicp::registration swicp::map)
