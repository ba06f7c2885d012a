#!/usr/bin/env bash
# Shared set-up for demo.sh and test.sh: make sure the Debian packages are there, configure, build.
# Sourced, not run. Honours SWICP_PRESET (default: release) and SWICP_JOBS (default: nproc).
# Sets no shell options: the scripts that source it set their own (-euo pipefail), and a developer who
# sources it in an interactive shell keeps theirs (a `set -e` here would end that shell at the first
# command that fails, e.g. a grep without a match). So the functions chain their steps with &&.

SWICP_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SWICP_PRESET="${SWICP_PRESET:-release}"
SWICP_BUILD_DIR="${SWICP_ROOT}/build/${SWICP_PRESET}"
SWICP_JOBS="${SWICP_JOBS:-$(nproc)}"
# ccache hashes absolute paths unless told the tree root: with this, a fresh clone in another folder
# (every CI run) reuses the objects an earlier clone compiled.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-${SWICP_ROOT}}"
# Builds with debug info (the asan preset) would still hash the absolute build folder; the price of not
# hashing it is that cached objects may name another clone's folder in their debug info.
export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"

# Package -> a file it installs, so the check needs no apt database queries.
SWICP_PACKAGES=(
  "cmake:/usr/bin/cmake" "g++:/usr/bin/g++" "make:/usr/bin/make" "pkg-config:/usr/bin/pkg-config"
  "libpcl-dev:/usr/include/pcl-1.13/pcl/point_types.h" "libeigen3-dev:/usr/include/eigen3/Eigen/Core"
  "libflann-dev:/usr/include/flann/flann.hpp" "libboost-program-options-dev:/usr/include/boost/program_options.hpp"
  "libgtest-dev:/usr/include/gtest/gtest.h" "libgmock-dev:/usr/include/gmock/gmock.h"
  "libbenchmark-dev:/usr/include/benchmark/benchmark.h" "ccache:/usr/bin/ccache"
  "clang-format:/usr/bin/clang-format"  # the style check of scripts/test.sh (scripts/check_format.sh)
  # Python bindings (python/) and the experiment tools: Debian's interpreter is the one with numpy.
  "python3-dev:/usr/include/python3.11/Python.h" "pybind11-dev:/usr/include/pybind11/pybind11.h"
  "python3-numpy:/usr/lib/python3/dist-packages/numpy/__init__.py"
  "python3-scipy:/usr/lib/python3/dist-packages/scipy/__init__.py"
  "python3-pytest:/usr/lib/python3/dist-packages/pytest/__init__.py"
  # swicp_sweep's backends: GNU parallel, and a one-node Slurm the tests start on localhost.
  "parallel:/usr/bin/parallel" "slurm-wlm:/usr/sbin/slurmctld" "munge:/usr/sbin/munged"
)

swicp_missing_packages() {
  local entry missing=()
  for entry in "${SWICP_PACKAGES[@]}"; do
    [ -e "${entry#*:}" ] || missing+=("${entry%%:*}")
  done
  echo "${missing[@]:-}"
}

swicp_install_packages() {
  local missing
  missing="$(swicp_missing_packages)"
  [ -z "${missing// /}" ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    echo "swicp: missing packages. Run as root:" >&2
    echo "  apt-get update && apt-get install -y --no-install-recommends ${missing}" >&2
    return 1
  fi
  echo "swicp: installing ${missing}"
  export DEBIAN_FRONTEND=noninteractive
  # shellcheck disable=SC2086
  apt-get update -qq && apt-get install -y -qq --no-install-recommends ${missing} >/dev/null
}

swicp_configure_and_build() {
  cmake --preset "${SWICP_PRESET}" -S "${SWICP_ROOT}" >/dev/null &&
    cmake --build "${SWICP_BUILD_DIR}" -j "${SWICP_JOBS}"
}
