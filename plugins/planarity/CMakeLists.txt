include(SwicpPlugin)
swicp_add_weight_plugin(planarity SOURCES planarity.cpp)
