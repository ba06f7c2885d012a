# Installs this build to a temporary prefix and builds examples/ against it (issue: plugin authoring).
add_test(NAME install_and_examples COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/test_install.sh" "${PROJECT_BINARY_DIR}")
set_tests_properties(install_and_examples PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
