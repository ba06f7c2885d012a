swicp_add_test(test_sim SOURCES test_scan.cpp test_sequence.cpp test_labels.cpp test_platforms.cpp LIBS swicp::sim swicp::io)

# Bad command lines: non-zero exit and one clear line on stderr (checked by expect_failure.cmake).
set(sim_app $<TARGET_FILE:swicp_simulate>)
set(sim_tmp "${CMAKE_CURRENT_BINARY_DIR}/app_out")
function(swicp_sim_expect_failure name regex)
  add_test(NAME test_sim_app.${name}
           COMMAND ${CMAKE_COMMAND} -DAPP=${sim_app} "-DARGS=${ARGN}" "-DREGEX=${regex}"
                   -P ${PROJECT_SOURCE_DIR}/test/cmake/expect_failure.cmake)
endfunction()
swicp_sim_expect_failure(unknown_scenario "unknown scenario 'downtown'" --scenario downtown --frames 1 --out ${sim_tmp}/a)
swicp_sim_expect_failure(zero_frames "--frames: must be at least 1" --scenario urban --frames 0 --out ${sim_tmp}/b)
swicp_sim_expect_failure(negative_frames "--frames: must be at least 1" --scenario urban --frames -3 --out ${sim_tmp}/c)
swicp_sim_expect_failure(unwritable_out "cannot create output folder" --scenario urban --frames 1 --sensor vlp32 --out /proc/swicp_sim_out)
swicp_sim_expect_failure(unknown_sensor "unknown sensor model 'hdl32'" --scenario urban --frames 1 --sensor hdl32 --out ${sim_tmp}/d)
swicp_sim_expect_failure(bad_labels "--labels: must be 'gt' or 'predicted'" --scenario urban --frames 1 --labels noisy --out ${sim_tmp}/e)
swicp_sim_expect_failure(missing_out "the option '--out' is required" --scenario urban --frames 1)
swicp_sim_expect_failure(missing_trajectory "no_such_poses.txt" --scenario urban --frames 1 --sensor vlp32 --trajectory ${sim_tmp}/no_such_poses.txt --out ${sim_tmp}/f)
swicp_sim_expect_failure(bad_render "unsupported picture format '.jpg'" --scenario urban --frames 1 --render ${sim_tmp}/x.jpg --out ${sim_tmp}/g)
swicp_sim_expect_failure(unknown_platform "unknown platform 'drone'" --scenario urban --frames 1 --platform drone --out ${sim_tmp}/h)
swicp_sim_expect_failure(zero_rate "--rate: must be in (0, 100]" --scenario urban --frames 1 --rate 0 --out ${sim_tmp}/i)
swicp_sim_expect_failure(high_rate "--rate: must be in (0, 100]" --scenario urban --frames 1 --rate 250 --out ${sim_tmp}/j)
swicp_sim_expect_failure(text_rate "--rate" --scenario urban --frames 1 --rate fast --out ${sim_tmp}/k)
swicp_sim_expect_failure(walker_trajectory "only --platform car" --scenario urban --frames 1 --platform handheld --trajectory ${sim_tmp}/no_such_poses.txt --out ${sim_tmp}/l)
