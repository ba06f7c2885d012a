#!/usr/bin/env bash
# The whole test suite: install what is missing, check the C++ style, build, run every ctest test and
# print the summary.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

swicp_install_packages
bash "${SWICP_ROOT}/scripts/check_format.sh"
swicp_configure_and_build
cd "${SWICP_BUILD_DIR}"
ctest --output-on-failure -j "${SWICP_JOBS}" --timeout 900
