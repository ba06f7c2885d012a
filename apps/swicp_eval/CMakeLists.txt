# The target is swicp_eval_cli because "swicp_eval" is the eval library's target; the binary is swicp_eval.
add_executable(swicp_eval_cli main.cpp)
swicp_target_options(swicp_eval_cli)
target_link_libraries(swicp_eval_cli PRIVATE swicp::eval swicp::io Boost::program_options)
set_target_properties(swicp_eval_cli PROPERTIES OUTPUT_NAME swicp_eval RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/apps")
install(TARGETS swicp_eval_cli EXPORT swicpTargets)
