include(SwicpPlugin)
swicp_add_weight_plugin(dynamic_filter SOURCES dynamic_filter.cpp)
