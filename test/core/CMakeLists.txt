swicp_add_test(test_core SOURCES test_point_types.cpp test_ini.cpp test_key_table.cpp test_label_map.cpp LIBS swicp::core)
