# The plugin ABI as an interface target: what a plugin (in-tree or out-of-tree) compiles against.
# Standard library only, so it carries no PCL/Eigen include paths (core's folder only for the header-only
# swicp/core/spelling.hpp that plugin_helpers.hpp uses; installed, every header shares one folder).
add_library(swicp_plugin_abi INTERFACE)
add_library(swicp::plugin_abi ALIAS swicp_plugin_abi)
target_include_directories(swicp_plugin_abi INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/modules/core/include>
                                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(swicp_plugin_abi INTERFACE cxx_std_20)
set_target_properties(swicp_plugin_abi PROPERTIES EXPORT_NAME plugin_abi)
install(TARGETS swicp_plugin_abi EXPORT swicpTargets)

# Loader and pipeline: dlopen, so libdl (part of glibc >= 2.34, CMAKE_DL_LIBS covers older ones).
swicp_add_library(weighting
  SOURCES src/weight_error.cpp src/plugin_loader.cpp src/weight_pipeline.cpp src/plugin_docs.cpp
  PUBLIC_LIBS swicp::core swicp::plugin_abi
  PRIVATE_LIBS ${CMAKE_DL_LIBS})
