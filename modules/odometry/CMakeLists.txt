# The per-frame odometry pipeline and the sequence runner behind swicp_odometry.
set(_odometry_sources src/config.cpp src/preprocess.cpp src/motion.cpp src/frame_result.cpp)
set(_odometry_libs swicp::core swicp::map)
# The pipeline needs every module it composes; until they exist the building blocks still build.
set(SWICP_ODOMETRY_FULL OFF)
if(TARGET swicp::io AND TARGET swicp::eval AND TARGET swicp::registration
   AND TARGET swicp::weighting)
  set(SWICP_ODOMETRY_FULL ON)
  list(APPEND _odometry_sources src/pipeline.cpp src/recovery_search.cpp src/scan_scale.cpp src/runner.cpp src/map_export.cpp)
  list(APPEND _odometry_libs swicp::io swicp::eval swicp::registration swicp::weighting)
endif()
set_property(GLOBAL PROPERTY SWICP_ODOMETRY_FULL ${SWICP_ODOMETRY_FULL})
swicp_add_library(odometry SOURCES ${_odometry_sources} PUBLIC_LIBS ${_odometry_libs})
