swicp_add_library(map
  SOURCES src/voxel_map_config.cpp src/label_evidence.cpp src/voxel_map.cpp src/voxel_map_remove.cpp
          src/voxel_map_search.cpp src/voxel_map_normals.cpp
  PUBLIC_LIBS swicp::core)
