# Registration: the weighted point-to-plane estimator, the map correspondence search and SemanticICP.
# PCL's templated registration code is compiled for swicp's point types in src/*.cpp only.
swicp_add_library(registration
  SOURCES src/point_to_plane_solver.cpp src/map_correspondence_estimation.cpp src/semantic_icp.cpp
          src/target_normals.cpp src/icp_settings.cpp
  PUBLIC_LIBS swicp::core swicp::map Threads::Threads)
# Only the header-only plugin ABI is needed from weighting (the batch struct), not its loader.
target_include_directories(swicp_registration PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/modules/weighting/include>)
