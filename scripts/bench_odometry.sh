#!/usr/bin/env bash
# Per-frame runtime of swicp_odometry on HDL-64E-size scans at 1 and 2 threads, from frames.csv.
# Usage: scripts/bench_odometry.sh [BUILD_DIR] [FRAMES]   (default build/release, 100 frames)
# Uses a simulated hdl64 urban sequence (seed 11) and, when present, the six real KITTI scans.
# Reports median and p95 of runtime_ms (wall time of the pipeline per frame, scan reading excluded) and
# of cpu_ms (process CPU time over the same span, all threads), skipping frame 0 (no registration).
# On a shared machine wall time is inflated by other jobs; CPU time is not (much), so both are printed
# with the load average. Outputs go to $SWICP_BENCH_OUT (default BUILD_DIR/bench_odometry).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-${ROOT}/build/release}"
FRAMES="${2:-100}"
OUT="${SWICP_BENCH_OUT:-${BUILD}/bench_odometry}"
SIM="${BUILD}/apps/swicp_simulate"
ODO="${BUILD}/apps/swicp_odometry"
for exe in "${SIM}" "${ODO}"; do
  [ -x "${exe}" ] || { echo "bench_odometry.sh: ${exe} missing (build targets swicp_simulate swicp_odometry_cli)" >&2; exit 2; }
done
mkdir -p "${OUT}"

stats() {  # frames.csv -> "wall median/p95, Hz; cpu median/p95, Hz"
  python3 - "$1" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))[1:]
def summary(column):
    ms = sorted(float(r[column]) for r in rows)
    med = ms[len(ms) // 2]
    p95 = ms[min(len(ms) - 1, int(round(0.95 * (len(ms) - 1))))]
    return f"median {med:6.1f} p95 {p95:6.1f} ms {1000.0 / med:5.1f} Hz"
print(f"wall {summary('runtime_ms')} | cpu {summary('cpu_ms')} | {len(rows)} frames")
PY
}

SEQ="${OUT}/urban_hdl64_${FRAMES}"
[ -d "${SEQ}/velodyne" ] || "${SIM}" --scenario urban --frames "${FRAMES}" --seed 11 --sensor hdl64 --out "${SEQ}" >/dev/null
sequences=("${SEQ}")
KITTI="${ROOT}/../shared/data/kitti_hdl64_6frames/sequences/00"
[ -d "${KITTI}" ] && sequences+=("${KITTI}")

echo "machine: $(nproc) cores, $(uptime | sed 's/.*load average/load average/')"
for seq in "${sequences[@]}"; do
  name="$(basename "$(dirname "${seq}")")_$(basename "${seq}")"
  [ "${seq}" = "${SEQ}" ] && name="sim_$(basename "${seq}")"
  [ "${seq}" = "${KITTI}" ] && name="kitti_hdl64_6frames"
  for config in uniform default; do
    for threads in 1 2; do
      run="${OUT}/${name}_${config}_t${threads}"
      "${ODO}" --sequence "${seq}" --config "${ROOT}/configs/semantickitti/${config}.ini" --threads "${threads}" \
        --output "${run}" --quiet >/dev/null
      printf '%-24s %-8s t%d: %s\n' "${name}" "${config}" "${threads}" "$(stats "${run}/frames.csv")"
    done
  done
done
# The geometric pseudo-classes' cost (issue: <= 15 % of a frame): the same sequence with the scan's
# labels replaced by pseudo-classes, against the same stages without them, CPU medians as a ratio.
cpu_median() {
  python3 -c "import csv,sys,statistics;print(statistics.median(float(r['cpu_ms']) for r in list(csv.DictReader(open(sys.argv[1])))[1:]))" "$1"
}
"${ODO}" --sequence "${SEQ}" --config "${ROOT}/configs/geometric/uniform.ini" --output "${OUT}/pseudo_off" --quiet \
  --set odometry.pseudo_classes=false >/dev/null
"${ODO}" --sequence "${SEQ}" --config "${ROOT}/configs/geometric/uniform.ini" --output "${OUT}/pseudo_on" --quiet \
  --set odometry.pseudo_classes_on_labelled=true >/dev/null
off=$(cpu_median "${OUT}/pseudo_off/frames.csv")
on=$(cpu_median "${OUT}/pseudo_on/frames.csv")
python3 -c "import sys;a,b=map(float,sys.argv[1:]);print(f'pseudo-classes: cpu median {b:.1f} ms vs {a:.1f} ms without, ratio {b/a:.3f}')" "${off}" "${on}"
echo "after: $(uptime | sed 's/.*load average/load average/')"
