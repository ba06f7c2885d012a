include(SwicpPlugin)
swicp_add_weight_plugin(robust_kernel SOURCES robust_kernel.cpp)
