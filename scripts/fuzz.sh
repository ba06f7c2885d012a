#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang + ASan + UBSan in build/fuzz and runs each for
# SECONDS_PER_TARGET seconds (default 30), one at a time on one core. Prints executions and crashes
# per target. Every crash, leak, timeout or out-of-memory input is copied into
# test/reliability/crashes/<target>/, where test_reliability replays it (commit it with the fix).
#
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]     e.g. scripts/fuzz.sh 60 ini poses
# Env:   SWICP_JOBS (build parallelism, default 2), SWICP_FUZZ_RESTARTS (default 5: after a crash
#        the target restarts for the remaining time, at most this many times),
#        SWICP_FUZZ_SKIP_BUILD=1 (run the executables already built, e.g. while a module is half-written).
# Replay one input: build/fuzz/fuzz/fuzz_<target> <file>
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${ROOT}/build/fuzz"
SECONDS_PER_TARGET="${1:-30}"
shift || true
JOBS="${SWICP_JOBS:-2}"
RESTARTS="${SWICP_FUZZ_RESTARTS:-5}"
# A smaller ASan quarantine keeps each fuzzer near 150 MB instead of 500 MB on a shared machine.
export ASAN_OPTIONS="${ASAN_OPTIONS:-quarantine_size_mb=64:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

if ! command -v clang++ >/dev/null; then
  echo "fuzz.sh: clang++ not found. Run as root: apt-get install -y clang libclang-rt-14-dev" >&2
  exit 1
fi

if [ "${SWICP_FUZZ_SKIP_BUILD:-0}" = 1 ]; then
  echo "fuzz.sh: SWICP_FUZZ_SKIP_BUILD=1: running the executables already in ${BUILD}"
else
  echo "fuzz.sh: configuring ${BUILD} (clang, ASan+UBSan+libFuzzer)"
  CC=clang CXX=clang++ cmake -S "${ROOT}" -B "${BUILD}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSWICP_FUZZ=ON \
    -DSWICP_BUILD_TESTS=OFF -DSWICP_BUILD_BENCHMARKS=OFF >"${BUILD}.configure.log" 2>&1 ||
    { cat "${BUILD}.configure.log" >&2; exit 1; }
  cmake --build "${BUILD}" -j "${JOBS}" --target swicp_fuzzers >"${BUILD}.build.log" 2>&1 ||
    { tail -40 "${BUILD}.build.log" >&2; exit 1; }
fi

mapfile -t ALL < <(grep -v '^$' "${BUILD}/fuzz/harnesses.txt")
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=("${ALL[@]}")

# Per-target options: input size cap and dictionary (binary formats get no dictionary).
max_len_of() { case "$1" in kitti_bin|labels) echo 4096 ;; *) echo 2048 ;; esac; }
dict_of() {
  case "$1" in
    ini|label_map|weight_params) echo "${ROOT}/fuzz/dict/ini.dict" ;;
    poses|calib) echo "${ROOT}/fuzz/dict/text_numbers.dict" ;;
  esac
}

# Runs one target until its time is used up; a crash ends a libFuzzer run, so restart after one.
# Prints "<executions> <findings>" on the last line of stdout.
run_target() {
  local name="$1" exe="${BUILD}/fuzz/fuzz_${name}" work="${BUILD}/corpus/${name}"
  local artifacts="${BUILD}/artifacts/${name}" log="${BUILD}/logs/${name}.log"
  local seeds="${ROOT}/fuzz/corpus/${name}" dict
  rm -rf "${artifacts}"
  mkdir -p "${work}" "${artifacts}" "$(dirname "${log}")"
  [ -d "${seeds}" ] && cp -n "${seeds}"/* "${work}/" 2>/dev/null || true
  dict="$(dict_of "${name}")"
  : >"${log}"
  local deadline=$((SECONDS + SECONDS_PER_TARGET)) execs=0 runs=0 left n
  while left=$((deadline - SECONDS)); [ "${left}" -gt 0 ] && [ "${runs}" -le "${RESTARTS}" ]; do
    runs=$((runs + 1))
    # -jobs is not used: a plain libFuzzer run is one process on one core.
    "${exe}" "${work}" -max_total_time="${left}" -max_len="$(max_len_of "${name}")" -timeout=10 \
      -rss_limit_mb=1024 -print_final_stats=1 -artifact_prefix="${artifacts}/" \
      ${dict:+-dict="${dict}"} >>"${log}" 2>&1 || true
    n="$(grep -o 'stat::number_of_executed_units: [0-9]*' "${log}" | tail -1 | awk '{print $2}')"
    execs=$((execs + ${n:-0}))
    # a clean finish means the time is up
    tail -5 "${log}" | grep -q '^Done [0-9]* runs' && break
  done
  echo "${execs} $(find "${artifacts}" -type f | wc -l)"
}

printf '%-14s %12s %10s %8s %s\n' target executions exec/s corpus findings
status=0
for name in "${TARGETS[@]}"; do
  if [ ! -x "${BUILD}/fuzz/fuzz_${name}" ]; then
    echo "fuzz.sh: no target '${name}' (available: ${ALL[*]})" >&2
    exit 1
  fi
  start=${SECONDS}
  read -r execs findings < <(run_target "${name}" | tail -1)
  elapsed=$((SECONDS - start)); [ "${elapsed}" -gt 0 ] || elapsed=1
  corpus="$(find "${BUILD}/corpus/${name}" -type f | wc -l)"
  printf '%-14s %12s %10s %8s %s\n' "${name}" "${execs}" "$((execs / elapsed))" "${corpus}" "${findings}"
  if [ "${findings}" -gt 0 ]; then
    status=1
    mkdir -p "${ROOT}/test/reliability/crashes/${name}"
    cp -n "${BUILD}/artifacts/${name}"/* "${ROOT}/test/reliability/crashes/${name}/"
    echo "  -> inputs copied to test/reliability/crashes/${name}/ (log: ${BUILD}/logs/${name}.log)"
  fi
done
exit "${status}"
