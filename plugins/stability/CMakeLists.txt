include(SwicpPlugin)
swicp_add_weight_plugin(stability SOURCES stability.cpp)
