# swicp_add_weight_plugin(<name> SOURCES ... [LIBS ...] [OUTPUT_DIRECTORY dir] [INSTALL_DESTINATION dir] [NO_INSTALL])
#
# Builds a weight plugin as a MODULE library named libswicp_plugin_<name>.so (target swicp_plugin_<name>)
# with hidden visibility, so only the SWICP_WEIGHT_PLUGIN entry point is exported. Works in the swicp
# tree and from an installed package (find_package(swicp) provides swicp::plugin_abi and this file).
# Defaults: OUTPUT_DIRECTORY = SWICP_BUILD_PLUGIN_DIR when set; INSTALL_DESTINATION = SWICP_INSTALL_PLUGIN_DIR
# when set, else lib/swicp/plugins.
function(swicp_add_weight_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY;INSTALL_DESTINATION" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "swicp_add_weight_plugin(${name}): SOURCES is required")
  endif()
  if(NOT TARGET swicp::plugin_abi)
    message(FATAL_ERROR "swicp_add_weight_plugin(${name}): target swicp::plugin_abi not found "
                        "(add modules/weighting first, or find_package(swicp) out of tree)")
  endif()
  set(target swicp_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE swicp::plugin_abi ${ARG_LIBS})
  target_compile_features(${target} PRIVATE cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF CXX_VISIBILITY_PRESET hidden
                                             VISIBILITY_INLINES_HIDDEN ON OUTPUT_NAME swicp_plugin_${name})
  if(COMMAND swicp_target_options)
    swicp_target_options(${target})  # in-tree: the project's warnings and sanitizer flags
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  endif()
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
    # An unresolved symbol should fail the build, not the dlopen at run time.
    target_link_options(${target} PRIVATE -Wl,--no-undefined)
  endif()
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${ARG_OUTPUT_DIRECTORY}")
  elseif(DEFINED SWICP_BUILD_PLUGIN_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${SWICP_BUILD_PLUGIN_DIR}")
  endif()
  if(NOT ARG_NO_INSTALL)
    if(ARG_INSTALL_DESTINATION)
      set(destination "${ARG_INSTALL_DESTINATION}")
    elseif(DEFINED SWICP_INSTALL_PLUGIN_DIR)
      set(destination "${SWICP_INSTALL_PLUGIN_DIR}")
    else()
      set(destination "lib/swicp/plugins")
    endif()
    install(TARGETS ${target} LIBRARY DESTINATION "${destination}")
  endif()
endfunction()
