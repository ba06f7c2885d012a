swicp_add_library(core
  SOURCES src/error.cpp src/ini.cpp src/key_table.cpp src/label_map.cpp src/paths.cpp src/pcl_instantiations.cpp
  PUBLIC_LIBS Eigen3::Eigen ${PCL_LIBRARIES} Threads::Threads)
target_include_directories(swicp_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_compile_definitions(swicp_core PUBLIC ${PCL_DEFINITIONS}
  PRIVATE SWICP_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs"
          SWICP_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_PREFIX}/${SWICP_INSTALL_CONFIG_DIR}"
          SWICP_BUILD_PLUGIN_DIR="${SWICP_BUILD_PLUGIN_DIR}"
          SWICP_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${SWICP_INSTALL_PLUGIN_DIR}")
