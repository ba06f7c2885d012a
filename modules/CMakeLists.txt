# Modules in dependency order: core <- io, eval, map, weighting <- registration <- odometry; sim uses io.
foreach(module core io eval weighting map registration sim odometry)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()

# The documented name of the plugin ABI target (swicp::plugin_abi is the same target).
if(TARGET swicp_plugin_abi)
  add_library(swicp::plugin_api ALIAS swicp_plugin_abi)
endif()
