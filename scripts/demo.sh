#!/usr/bin/env bash
# The main job: build swicp and run the demo on the synthetic default sequences.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

swicp_install_packages
swicp_configure_and_build
BIN="${SWICP_BUILD_DIR}/apps"
OUT="${SWICP_DEMO_OUT:-${SWICP_ROOT}/build/demo}"
mkdir -p "${OUT}"
echo "swicp demo: output in ${OUT}"
