#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer: configures the `asan`
# preset (build/asan, RelWithDebInfo, SWICP_SANITIZE=ON), builds, runs every ctest test with the
# preset's ASAN_OPTIONS/UBSAN_OPTIONS (leak detection on, UBSan fatal), and prints how long each
# part took. Exit status: non-zero when the build fails or any test fails or a sanitizer reports.
#
# Usage: scripts/asan.sh [extra ctest arguments, e.g. -R test_io]
# Env:   SWICP_JOBS (build and ctest parallelism, default nproc)
set -euo pipefail
export SWICP_PRESET=asan
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

swicp_install_packages

start=${SECONDS}
swicp_configure_and_build
build_seconds=$((SECONDS - start))

start=${SECONDS}
status=0
# The test preset carries the sanitizer environment; --timeout is generous because ASan runs 2-5x slower.
(cd "${SWICP_ROOT}" && ctest --preset asan -j "${SWICP_JOBS}" --timeout 1800 "$@") || status=$?
test_seconds=$((SECONDS - start))

echo "asan.sh: configure+build ${build_seconds} s, ctest ${test_seconds} s (jobs ${SWICP_JOBS}), exit ${status}"
exit "${status}"
