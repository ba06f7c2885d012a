swicp_add_test(test_map
  SOURCES test_config.cpp test_label_evidence.cpp test_insert.cpp test_normals.cpp test_search.cpp test_voxel_table.cpp
  LIBS swicp::map)
