include(SwicpPlugin)
swicp_add_weight_plugin(class_weight SOURCES class_weight.cpp)
