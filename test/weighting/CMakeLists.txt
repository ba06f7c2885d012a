include(SwicpPlugin)

# Test plugins live in their own folder, never in the built-in plugin directory.
set(test_plugin_dir "${CMAKE_CURRENT_BINARY_DIR}/test_plugins")
set(test_plugins "")
function(swicp_test_plugin name kind source)
  swicp_add_weight_plugin(${name} SOURCES plugins/${source} OUTPUT_DIRECTORY "${test_plugin_dir}" NO_INSTALL)
  target_compile_definitions(swicp_plugin_${name} PRIVATE TEST_PLUGIN_KIND=${kind} TEST_PLUGIN_NAME="${name}")
  set(test_plugins ${test_plugins} swicp_plugin_${name} PARENT_SCOPE)
endfunction()
swicp_test_plugin(test_no_symbol 0 raw_plugins.cpp)
swicp_test_plugin(test_wrong_abi 1 raw_plugins.cpp)
swicp_test_plugin(test_small_descriptor 2 raw_plugins.cpp)
swicp_test_plugin(test_create_fails 3 raw_plugins.cpp)
swicp_test_plugin(test_wrong_name 4 raw_plugins.cpp)
swicp_test_plugin(test_first_layout 5 raw_plugins.cpp)
swicp_test_plugin(test_constant 10 helper_plugins.cpp)
swicp_test_plugin(test_bad_values 11 helper_plugins.cpp)
swicp_test_plugin(test_throws 12 helper_plugins.cpp)

set(builtin_plugins swicp_plugin_stability swicp_plugin_robust_kernel swicp_plugin_semantic_compatibility
                    swicp_plugin_class_weight swicp_plugin_dynamic_filter swicp_plugin_adaptive_class_weight
                    swicp_plugin_planarity)

swicp_add_test(test_weighting
  SOURCES test_batch.cpp test_plugin_formulas.cpp test_loader.cpp test_pipeline.cpp test_helpers.cpp
          test_configs.cpp test_docs.cpp test_adaptive_class_weight.cpp
  LIBS swicp::weighting ${CMAKE_DL_LIBS})
target_compile_definitions(test_weighting PRIVATE SWICP_TEST_PLUGIN_DIR="${test_plugin_dir}")
add_dependencies(test_weighting ${test_plugins} ${builtin_plugins})

# Regenerates or checks the plugin section of docs/config.md from the built plugins' param docs:
#   swicp_plugin_docs --check|--write <repo>/docs/config.md
add_executable(swicp_plugin_docs tools/plugin_docs_main.cpp)
swicp_target_options(swicp_plugin_docs)
target_link_libraries(swicp_plugin_docs PRIVATE swicp::weighting)
add_dependencies(swicp_plugin_docs ${builtin_plugins})

swicp_add_test(test_weighting_icp SOURCES test_weighting_icp.cpp LIBS swicp::weighting swicp::registration)
add_dependencies(test_weighting_icp ${builtin_plugins})
