# Reliability regression tests: every seed corpus input (fuzz/corpus/<harness>/) and every crash input
# the fuzzers ever found (test/reliability/crashes/<harness>/) replayed through the same harness the
# fuzzer used, plus catalogue items of docs/reliability.md that no module test covers.
include("${PROJECT_SOURCE_DIR}/fuzz/harness/harnesses.cmake")
set(reliability_sources test_fuzz_corpus.cpp ${SWICP_FUZZ_HARNESS_COMMON})
set(reliability_libs swicp::core)
foreach(name IN LISTS SWICP_FUZZ_HARNESSES)
  list(APPEND reliability_sources ${SWICP_FUZZ_HARNESS_${name}_SOURCE})
  list(APPEND reliability_libs ${SWICP_FUZZ_HARNESS_${name}_LIBS})
endforeach()
# Writers under a full disk / unwritable folder (io, frames.csv), and the CLI contract end to end
# (exit code, one-line error, outputs so far parseable).
list(APPEND reliability_sources test_disk_full.cpp test_app_errors.cpp)
list(APPEND reliability_libs swicp::io swicp::odometry swicp::output)
list(REMOVE_DUPLICATES reliability_libs)
swicp_add_test(test_reliability SOURCES ${reliability_sources} LIBS ${reliability_libs})
target_include_directories(test_reliability PRIVATE "${PROJECT_SOURCE_DIR}/fuzz")
if("weight_params" IN_LIST SWICP_FUZZ_HARNESSES AND SWICP_FUZZ_PLUGIN_TARGETS)
  add_dependencies(test_reliability ${SWICP_FUZZ_PLUGIN_TARGETS})
endif()
add_dependencies(test_reliability swicp_odometry_cli)
