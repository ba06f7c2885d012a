swicp_add_test(test_odometry
  SOURCES test_config.cpp test_preprocess.cpp test_motion.cpp test_frames_csv.cpp test_scan_scale.cpp
          test_pipeline.cpp test_runner.cpp test_real_platforms.cpp test_pseudo_classes.cpp test_pseudo_changes.cpp
          test_elevation_calibration.cpp test_deskew.cpp test_startup.cpp
  LIBS swicp::odometry swicp::output swicp::sim)

# The CLI itself: error messages and an end-to-end run through the simulator.
set(_odo $<TARGET_FILE:swicp_odometry_cli>)
add_test(NAME odometry_cli.help COMMAND ${_odo} --help)
set_tests_properties(odometry_cli.help PROPERTIES PASS_REGULAR_EXPRESSION "odometry\\.max_range")
# Bad command lines: a non-zero exit and one clear line on stderr (test/cmake/expect_failure.cmake).
set(_cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
set(_kitti ${PROJECT_SOURCE_DIR}/../shared/data/kitti_hdl64_6frames/sequences/00)
function(swicp_odometry_expect_failure name regex)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "NEEDS" "")
  set(_needs "")
  if(arg_NEEDS)
    set(_needs "-DNEEDS=${arg_NEEDS}")
  endif()
  add_test(NAME odometry_cli.${name}
           COMMAND ${CMAKE_COMMAND} -DAPP=${_odo} "-DARGS=${arg_UNPARSED_ARGUMENTS}" "-DREGEX=${regex}" ${_needs}
                   -P ${PROJECT_SOURCE_DIR}/test/cmake/expect_failure.cmake)
  set_tests_properties(odometry_cli.${name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP: ")
endfunction()
swicp_odometry_expect_failure(unknown_option "did you mean --sequence" --sequense x --output ${_cli_out})
swicp_odometry_expect_failure(missing_sequence "/nonexistent/seq: sequence folder not found"
                              --sequence /nonexistent/seq --output ${_cli_out})
swicp_odometry_expect_failure(unknown_key "did you mean 'max_range'" NEEDS ${_kitti}
                              --sequence ${_kitti} --output ${_cli_out} --set odometry.max_rnage=50)
add_test(NAME odometry_cli.end_to_end
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.sh ${CMAKE_BINARY_DIR}/apps ${CMAKE_CURRENT_BINARY_DIR}/e2e)
set_tests_properties(odometry_cli.end_to_end PROPERTIES PASS_REGULAR_EXPRESSION "end-to-end OK" TIMEOUT 300)
