# Modules in dependency order: core <- io, eval, map, weighting <- registration <- odometry <- output;
# sim uses io.
# A missing module is an error here, not a smaller build that silently drops its apps and tests.
foreach(module core io eval weighting map registration sim odometry output)
  if(NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    message(FATAL_ERROR "modules/${module}/CMakeLists.txt missing: every module is required")
  endif()
  add_subdirectory(${module})
endforeach()

# The documented name of the plugin ABI target (swicp::plugin_abi is the same target).
add_library(swicp::plugin_api ALIAS swicp_plugin_abi)
