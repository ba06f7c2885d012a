# Which fuzz harnesses can be built in this tree: one per parser, offered only once the module that
# owns the parser exists. Included by fuzz/CMakeLists.txt (one libFuzzer executable per harness) and by
# test/reliability/CMakeLists.txt (the corpus/crash regression test links all of them).
#
# Sets, in the including scope:
#   SWICP_FUZZ_HARNESS_DIR        this folder
#   SWICP_FUZZ_HARNESS_COMMON     sources every harness needs
#   SWICP_FUZZ_HARNESSES          harness names (= corpus folder names)
#   SWICP_FUZZ_HARNESS_<name>_SOURCE and SWICP_FUZZ_HARNESS_<name>_LIBS
#   SWICP_FUZZ_PLUGIN_TARGETS     the built-in plugin targets (weight_params loads them)
set(SWICP_FUZZ_HARNESS_DIR "${CMAKE_CURRENT_LIST_DIR}")
set(SWICP_FUZZ_HARNESS_COMMON "${SWICP_FUZZ_HARNESS_DIR}/registry.cpp" "${SWICP_FUZZ_HARNESS_DIR}/temp_input.cpp")
set(SWICP_FUZZ_HARNESSES "")

macro(swicp_offer_harness name library)
  set(_source "${SWICP_FUZZ_HARNESS_DIR}/${name}_harness.cpp")
  # Loud, not skipped: a harness whose library or source is missing would silently stop being tested.
  if(NOT TARGET ${library} OR NOT EXISTS "${_source}")
    message(FATAL_ERROR "fuzz harness ${name}: needs target ${library} and ${_source}")
  endif()
  list(APPEND SWICP_FUZZ_HARNESSES ${name})
  set(SWICP_FUZZ_HARNESS_${name}_SOURCE "${_source}")
  set(SWICP_FUZZ_HARNESS_${name}_LIBS ${library} ${ARGN})
endmacro()

swicp_offer_harness(ini swicp_core)
swicp_offer_harness(label_map swicp_core)
swicp_offer_harness(kitti_bin swicp_io)
swicp_offer_harness(labels swicp_io)
swicp_offer_harness(poses swicp_io)
swicp_offer_harness(calib swicp_io)
swicp_offer_harness(weight_params swicp_weighting)

# weight_params dlopens the built-in plugins at run time: whoever builds it must build them too.
set(SWICP_FUZZ_PLUGIN_TARGETS "")
if(EXISTS "${PROJECT_SOURCE_DIR}/plugins")
  get_property(_plugin_dirs DIRECTORY "${PROJECT_SOURCE_DIR}/plugins" PROPERTY SUBDIRECTORIES)
  foreach(_dir IN LISTS _plugin_dirs)
    get_property(_targets DIRECTORY "${_dir}" PROPERTY BUILDSYSTEM_TARGETS)
    list(APPEND SWICP_FUZZ_PLUGIN_TARGETS ${_targets})
  endforeach()
endif()
