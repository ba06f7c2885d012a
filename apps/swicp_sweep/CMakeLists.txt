# swicp_sweep is a standard-library Python 3 program: a launcher script <build>/apps/swicp_sweep that
# imports the package from the source tree, and an installed copy (bin/swicp_sweep + the package).
include(GNUInstallDirs)

set(SWEEP_PACKAGE_PARENT "${CMAKE_CURRENT_SOURCE_DIR}")
set(SWEEP_CONFIG_DIR "${PROJECT_SOURCE_DIR}/configs")
configure_file(swicp_sweep.in "${CMAKE_BINARY_DIR}/apps/swicp_sweep" @ONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

# Installed: bin/swicp_sweep finds the package in <prefix>/<libdir>/swicp/python and the configs in share/.
set(SWEEP_PACKAGE_PARENT "../${CMAKE_INSTALL_LIBDIR}/swicp/python")
set(SWEEP_CONFIG_DIR "../${CMAKE_INSTALL_DATADIR}/swicp/configs")
configure_file(swicp_sweep.in "${CMAKE_CURRENT_BINARY_DIR}/install/swicp_sweep" @ONLY)
install(PROGRAMS "${CMAKE_CURRENT_BINARY_DIR}/install/swicp_sweep" DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(DIRECTORY swicp_sweep DESTINATION "${CMAKE_INSTALL_LIBDIR}/swicp/python"
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
