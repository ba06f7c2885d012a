# libFuzzer executables, one per parser harness (fuzz/harness/). Needs clang: scripts/fuzz.sh
# configures build/fuzz with CC=clang CXX=clang++ -DSWICP_FUZZ=ON and runs every target.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SWICP_FUZZ=ON needs clang for libFuzzer: configure with CC=clang CXX=clang++")
endif()

include(harness/harnesses.cmake)

# Sanitizers make memory and UB bugs visible as crashes; -fno-sanitize-recover makes UBSan abort so
# libFuzzer keeps the input. The parsers' libraries get coverage instrumentation (fuzzer-no-link) too,
# otherwise libFuzzer would only see the harness's own branches.
set(SWICP_FUZZ_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
set(_instrumented "")
foreach(name IN LISTS SWICP_FUZZ_HARNESSES)
  list(APPEND _instrumented ${SWICP_FUZZ_HARNESS_${name}_LIBS})
endforeach()
list(REMOVE_DUPLICATES _instrumented)
foreach(library IN LISTS _instrumented)
  get_target_property(_type ${library} TYPE)
  if(NOT _type STREQUAL "INTERFACE_LIBRARY")
    target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link ${SWICP_FUZZ_SANITIZE})
  endif()
endforeach()

set(SWICP_FUZZ_TARGETS "")
foreach(name IN LISTS SWICP_FUZZ_HARNESSES)
  set(exe fuzz_${name})
  add_executable(${exe} fuzz_main.cpp ${SWICP_FUZZ_HARNESS_COMMON} ${SWICP_FUZZ_HARNESS_${name}_SOURCE})
  swicp_target_options(${exe})
  target_include_directories(${exe} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_options(${exe} PRIVATE -fsanitize=fuzzer ${SWICP_FUZZ_SANITIZE})
  target_link_options(${exe} PRIVATE -fsanitize=fuzzer ${SWICP_FUZZ_SANITIZE})
  target_link_libraries(${exe} PRIVATE ${SWICP_FUZZ_HARNESS_${name}_LIBS})
  list(APPEND SWICP_FUZZ_TARGETS ${exe})
endforeach()
# Plugins stay uninstrumented: they link with -Wl,--no-undefined, which the ASan runtime symbols of an
# instrumented shared library would break. Their parameters are still checked by the instrumented host.
if(TARGET fuzz_weight_params AND SWICP_FUZZ_PLUGIN_TARGETS)
  add_dependencies(fuzz_weight_params ${SWICP_FUZZ_PLUGIN_TARGETS})
endif()

# `cmake --build build/fuzz --target swicp_fuzzers` builds every fuzz executable and nothing else;
# the list of harnesses is written for scripts/fuzz.sh.
add_custom_target(swicp_fuzzers DEPENDS ${SWICP_FUZZ_TARGETS})
string(REPLACE ";" "\n" _names "${SWICP_FUZZ_HARNESSES}")
file(WRITE "${CMAKE_BINARY_DIR}/fuzz/harnesses.txt" "${_names}\n")
message(STATUS "swicp fuzz targets: ${SWICP_FUZZ_HARNESSES}")
