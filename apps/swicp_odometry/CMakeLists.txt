# Target swicp_odometry_cli because "swicp_odometry" is the odometry library's target; the binary is swicp_odometry.
add_executable(swicp_odometry_cli main.cpp console_report.cpp)
swicp_target_options(swicp_odometry_cli)
target_link_libraries(swicp_odometry_cli PRIVATE swicp::output Boost::program_options)
set_target_properties(swicp_odometry_cli PROPERTIES OUTPUT_NAME swicp_odometry
                                                    RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/apps")
install(TARGETS swicp_odometry_cli EXPORT swicpTargets)
