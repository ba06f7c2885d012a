# One place for the language standard, warnings and definitions every swicp target shares.
find_program(SWICP_CCACHE ccache)
if(SWICP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${SWICP_CCACHE}" CACHE STRING "" FORCE)
  set(CMAKE_C_COMPILER_LAUNCHER "${SWICP_CCACHE}" CACHE STRING "" FORCE)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SWICP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

function(swicp_target_options target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF CXX_VISIBILITY_PRESET hidden
                                             VISIBILITY_INLINES_HIDDEN ON)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  # Eigen's fixed-size vectorisation must match Debian's PCL build: never add -march flags here.
  if(SWICP_SANITIZE)
    # PUBLIC, so that whatever uses a sanitized library (a test, or an out-of-tree project built against
    # an installed sanitized package) is compiled and linked the same way: Eigen's aligned_malloc
    # switches to its hand-made aligned blocks under __SANITIZE_ADDRESS__, so an unsanitized consumer
    # that frees an Eigen-allocated buffer of ours (e.g. in an inlined destructor) frees a wrong pointer.
    target_compile_options(${target} PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer
                                            -fno-sanitize-recover=undefined)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()

# A library target that exports its symbols (default visibility) for the apps and tests.
function(swicp_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(swicp_${name} ${ARG_SOURCES})
  add_library(swicp::${name} ALIAS swicp_${name})
  swicp_target_options(swicp_${name})
  set_target_properties(swicp_${name} PROPERTIES CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF
                                                 EXPORT_NAME ${name} OUTPUT_NAME swicp_${name})
  target_include_directories(swicp_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(swicp_${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  install(TARGETS swicp_${name} EXPORT swicpTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# One GoogleTest executable per module, each test case discovered by ctest.
function(swicp_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  swicp_target_options(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/test")  # test/shared_data.hpp
  target_compile_definitions(${name} PRIVATE SWICP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SWICP_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
                                             SWICP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endfunction()
