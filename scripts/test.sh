#!/usr/bin/env bash
# The whole test suite: install what is missing, build, run every ctest test and print the summary.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

swicp_install_packages
swicp_configure_and_build
cd "${SWICP_BUILD_DIR}"
ctest --output-on-failure -j "${SWICP_JOBS}" --timeout 900
