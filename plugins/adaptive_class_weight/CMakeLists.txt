include(SwicpPlugin)
swicp_add_weight_plugin(adaptive_class_weight SOURCES adaptive_class_weight.cpp LIBS Eigen3::Eigen)
