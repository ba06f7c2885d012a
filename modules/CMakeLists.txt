# Modules in dependency order: core <- io, eval, map, weighting <- registration <- odometry; sim uses io.
foreach(module core io eval weighting map registration sim odometry)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()
