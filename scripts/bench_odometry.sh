#!/usr/bin/env bash
# Per-frame runtime of swicp_odometry on HDL-64E-size scans at 1 and 2 threads, from frames.csv.
# Usage: scripts/bench_odometry.sh [BUILD_DIR] [FRAMES]   (default build/release, 100 frames)
# Uses a simulated hdl64 urban sequence (seed 11) and, when present, the six real KITTI scans.
# Report median and p95 of runtime_ms (the pipeline's own per-frame time, file reading excluded).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-${ROOT}/build/release}"
FRAMES="${2:-100}"
OUT="${SWICP_BENCH_OUT:-${BUILD}/bench_odometry}"
SIM="${BUILD}/apps/swicp_simulate"
ODO="${BUILD}/apps/swicp_odometry"
mkdir -p "${OUT}"

stats() {  # frames.csv -> "median p95 Hz" of runtime_ms, skipping frame 0 (no registration)
  python3 - "$1" <<'PY'
import csv, sys
ms = sorted(float(r["runtime_ms"]) for i, r in enumerate(csv.DictReader(open(sys.argv[1]))) if i > 0)
med = ms[len(ms) // 2]
p95 = ms[min(len(ms) - 1, int(round(0.95 * (len(ms) - 1))))]
print(f"median {med:7.1f} ms   p95 {p95:7.1f} ms   {1000.0 / med:5.1f} Hz   ({len(ms)} frames)")
PY
}

SEQ="${OUT}/urban_hdl64"
[ -d "${SEQ}/velodyne" ] || "${SIM}" --scenario urban --frames "${FRAMES}" --seed 11 --sensor hdl64 --out "${SEQ}" >/dev/null
sequences=("${SEQ}")
KITTI="${ROOT}/../shared/data/kitti_hdl64_6frames/sequences/00"
[ -d "${KITTI}" ] && sequences+=("${KITTI}")

echo "machine: $(nproc) cores, $(uptime | sed 's/.*load average/load average/')"
for seq in "${sequences[@]}"; do
  for config in uniform default; do
    for threads in 1 2; do
      run="${OUT}/$(basename "$(dirname "${seq}")")_$(basename "${seq}")_${config}_t${threads}"
      "${ODO}" --sequence "${seq}" --config "${ROOT}/configs/semantickitti/${config}.ini" --threads "${threads}" \
        --output "${run}" --quiet
      printf '%-40s %-8s threads %d: %s\n' "$(basename "${seq}")" "${config}" "${threads}" "$(stats "${run}/frames.csv")"
    done
  done
done
