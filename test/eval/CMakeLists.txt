swicp_add_test(test_eval
  SOURCES test_kitti_metric.cpp test_trajectory_error.cpp test_report.cpp
  LIBS swicp::eval)

# swicp_eval end to end (exit codes, the printed table, one-line errors), via tests/eval/run_cli.cmake.
set(gt00 "${PROJECT_SOURCE_DIR}/../shared/data/kitti_gt_poses/00.txt")
set(inputs "${CMAKE_CURRENT_BINARY_DIR}/cli_inputs")
# Six poses 0.86 m apart (5.2 m in all): far below the 100 m of the shortest KITTI segment.
set(six "")
foreach(i RANGE 5)
  math(EXPR z_cm "${i} * 86")
  string(APPEND six "1 0 0 0 0 1 0 0 0 0 1 ${z_cm}e-2\n")
endforeach()
file(WRITE "${inputs}/six_poses.txt" "${six}")
file(WRITE "${inputs}/eleven.txt" "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n")
file(WRITE "${inputs}/calib_no_tr.txt" "P0: 1 0 0 0 0 1 0 0 0 0 1 0\n")

function(swicp_cli_test name)
  cmake_parse_arguments(ARG "ONE_LINE_ERROR" "RC;REQUIRE;JSON" "ARGS;STDOUT;STDERR;JSON_HAS;JSON_LACKS" ${ARGN})
  string(REPLACE ";" "|" args "${ARG_ARGS}")
  string(REPLACE ";" "|" out "${ARG_STDOUT}")
  string(REPLACE ";" "|" err "${ARG_STDERR}")
  string(REPLACE ";" "|" json_has "${ARG_JSON_HAS}")
  string(REPLACE ";" "|" json_lacks "${ARG_JSON_LACKS}")
  add_test(NAME swicp_eval.${name}
           COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:swicp_eval_cli>" "-DARGS=${args}" "-DRC=${ARG_RC}"
                   "-DSTDOUT=${out}" "-DSTDERR=${err}" "-DONE_LINE_ERROR=${ARG_ONE_LINE_ERROR}"
                   "-DREQUIRE=${ARG_REQUIRE}" "-DJSON=${ARG_JSON}" "-DJSON_HAS=${json_has}"
                   "-DJSON_LACKS=${json_lacks}" -P "${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake")
  set_tests_properties(swicp_eval.${name} PROPERTIES SKIP_REGULAR_EXPRESSION "SWICP_SKIP")
endfunction()

swicp_cli_test(gt00_against_itself_is_zero_over_3283_segments REQUIRE "${gt00}" RC 0
  ARGS --gt ${gt00} --est ${gt00} --json ${inputs}/self.json --svg ${inputs}/self.svg
  STDOUT "segments +3283[^0-9]" "translation +0\\.0000 %" "rotation +0\\.0000 deg/100 m"
         "100 +445 +0\\.0000 +0\\.0000" "Absolute trajectory error" "position +rmse 0\\.0000"
  JSON ${inputs}/self.json JSON_HAS "\"segment_count\": 3283" "\"has_segments\": true" JSON_LACKS "nan" "inf")
swicp_cli_test(six_poses_have_no_100m_segment RC 0
  ARGS --gt ${inputs}/six_poses.txt --est ${inputs}/six_poses.txt --json ${inputs}/six.json
  STDOUT "no segment >= 100 m" "Relative pose error, consecutive frames \\(5 pairs\\)" "\\(6 poses\\)"
  JSON ${inputs}/six.json JSON_HAS "\"has_segments\": false" "\"translation_percent\": null" "\"pairs\": 5"
  JSON_LACKS "nan" "inf")
swicp_cli_test(pose_count_mismatch_is_one_line_error REQUIRE "${gt00}" RC 1 ONE_LINE_ERROR
  ARGS --gt ${gt00} --est ${inputs}/six_poses.txt
  STDERR "six_poses\\.txt: has 6 poses but .*00\\.txt has 4541")
swicp_cli_test(pose_line_with_11_numbers_names_file_and_line RC 1 ONE_LINE_ERROR
  ARGS --gt ${inputs}/six_poses.txt --est ${inputs}/eleven.txt
  STDERR "eleven\\.txt:2: expected 12 numbers")
swicp_cli_test(missing_file_is_named RC 1 ONE_LINE_ERROR
  ARGS --gt ${inputs}/six_poses.txt --est ${inputs}/does_not_exist.txt
  STDERR "does_not_exist\\.txt: no such file")
swicp_cli_test(calib_without_tr_is_an_error RC 1 ONE_LINE_ERROR
  ARGS --gt ${inputs}/six_poses.txt --est ${inputs}/six_poses.txt --calib ${inputs}/calib_no_tr.txt --est-frame lidar
  STDERR "calib_no_tr\\.txt: no 'Tr:' line")
swicp_cli_test(missing_arguments_is_usage_error RC 2 ONE_LINE_ERROR ARGS --gt ${inputs}/six_poses.txt
  STDERR "--gt and --est are required")
swicp_cli_test(lidar_frame_without_calib_is_usage_error RC 2 ONE_LINE_ERROR
  ARGS --gt ${inputs}/six_poses.txt --est ${inputs}/six_poses.txt --est-frame lidar
  STDERR "needs --calib")
swicp_cli_test(unknown_frame_is_usage_error RC 2 ONE_LINE_ERROR
  ARGS --gt ${inputs}/six_poses.txt --est ${inputs}/six_poses.txt --est-frame world
  STDERR "must be 'camera' or 'lidar'")
swicp_cli_test(two_sequences_pool_their_segments REQUIRE "${gt00}" RC 0
  ARGS --gt ${gt00} --est ${gt00} --gt ${gt00} --est ${gt00} --json ${inputs}/pooled.json
  STDOUT "pooled over 2 sequences" "segments +6566[^0-9]"
  JSON ${inputs}/pooled.json JSON_HAS "\"pooled\": {" "\"segment_count\": 6566" JSON_LACKS "nan")
swicp_cli_test(unpaired_gt_and_est_is_usage_error RC 2 ONE_LINE_ERROR
  ARGS --gt ${inputs}/six_poses.txt --gt ${inputs}/six_poses.txt --est ${inputs}/six_poses.txt
  STDERR "one --est per --gt")
