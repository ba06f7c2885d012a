# swicp_sweep and swicp_tune are standard-library Python 3 programs: launcher scripts <build>/apps/swicp_sweep
# and swicp_tune that import the package from the source tree, and installed copies (bin/ + the package).
include(GNUInstallDirs)

set(SWEEP_PACKAGE_PARENT "${CMAKE_CURRENT_SOURCE_DIR}")
set(SWEEP_CONFIG_DIR "${PROJECT_SOURCE_DIR}/configs")
foreach(_tool swicp_sweep swicp_tune)
  configure_file(${_tool}.in "${CMAKE_BINARY_DIR}/apps/${_tool}" @ONLY
                 FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endforeach()

# Installed: bin/swicp_sweep finds the package in <prefix>/<libdir>/swicp/python and the configs in share/.
set(SWEEP_PACKAGE_PARENT "../${CMAKE_INSTALL_LIBDIR}/swicp/python")
set(SWEEP_CONFIG_DIR "../${CMAKE_INSTALL_DATADIR}/swicp/configs")
foreach(_tool swicp_sweep swicp_tune)
  configure_file(${_tool}.in "${CMAKE_CURRENT_BINARY_DIR}/install/${_tool}" @ONLY)
  install(PROGRAMS "${CMAKE_CURRENT_BINARY_DIR}/install/${_tool}" DESTINATION "${CMAKE_INSTALL_BINDIR}")
endforeach()
install(DIRECTORY swicp_sweep DESTINATION "${CMAKE_INSTALL_LIBDIR}/swicp/python"
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
