set(_tests test_config.cpp test_preprocess.cpp test_motion.cpp test_frames_csv.cpp test_scan_scale.cpp)
get_property(_odometry_full GLOBAL PROPERTY SWICP_ODOMETRY_FULL)
if(_odometry_full)
  list(APPEND _tests test_pipeline.cpp test_runner.cpp test_real_platforms.cpp)
endif()
swicp_add_test(test_odometry SOURCES ${_tests} LIBS swicp::odometry)

# The CLI itself: error messages and an end-to-end run through the simulator.
if(TARGET swicp_odometry_cli)
  set(_odo $<TARGET_FILE:swicp_odometry_cli>)
  add_test(NAME odometry_cli.help COMMAND ${_odo} --help)
  set_tests_properties(odometry_cli.help PROPERTIES PASS_REGULAR_EXPRESSION "odometry\\.max_range")
  add_test(NAME odometry_cli.unknown_option COMMAND ${_odo} --sequense x --output y)
  set_tests_properties(odometry_cli.unknown_option PROPERTIES PASS_REGULAR_EXPRESSION "did you mean --sequence")
  add_test(NAME odometry_cli.missing_sequence COMMAND ${_odo} --sequence /nonexistent/seq --output ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
  set_tests_properties(odometry_cli.missing_sequence PROPERTIES PASS_REGULAR_EXPRESSION "/nonexistent/seq: sequence folder not found")
  add_test(NAME odometry_cli.unknown_key
           COMMAND ${_odo} --sequence ${PROJECT_SOURCE_DIR}/../shared/data/kitti_hdl64_6frames/sequences/00
                   --output ${CMAKE_CURRENT_BINARY_DIR}/cli_out --set odometry.max_rnage=50)
  set_tests_properties(odometry_cli.unknown_key PROPERTIES PASS_REGULAR_EXPRESSION "did you mean 'max_range'|not found")
  if(TARGET swicp_simulate)
    add_test(NAME odometry_cli.end_to_end
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.sh ${CMAKE_BINARY_DIR}/apps ${CMAKE_CURRENT_BINARY_DIR}/e2e)
    set_tests_properties(odometry_cli.end_to_end PROPERTIES PASS_REGULAR_EXPRESSION "end-to-end OK" TIMEOUT 300)
  endif()
endif()
