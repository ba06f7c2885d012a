#!/usr/bin/env bash
# swicp_odometry next to a stock PCL scan-to-map odometry (bench/odometry/pcl_baseline_odometry:
# IterativeClosestPointWithNormals, VoxelGrid 0.2 m, 1 m correspondences) on simulated hand-held
# sequences, run back to back in this script: frame error (median / max against the exact ground truth)
# and CPU per frame, with the ratios baseline / swicp.
# Usage: scripts/bench_pcl_baseline.sh [BUILD_DIR] [FRAMES]   (default build/release, 120 frames)
# Sequences: urban and off-road hand-held at 2 Hz and 10 Hz (seeds 301-304, never used for tuning).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-${ROOT}/build/release}"
FRAMES="${2:-120}"
OUT="${SWICP_BENCH_OUT:-${BUILD}/bench_pcl_baseline}"
SIM="${BUILD}/apps/swicp_simulate"
ODO="${BUILD}/apps/swicp_odometry"
PCL="${BUILD}/bench/odometry/pcl_baseline_odometry"
for exe in "${SIM}" "${ODO}" "${PCL}"; do
  [ -x "${exe}" ] || { echo "bench_pcl_baseline.sh: ${exe} missing (build it first)" >&2; exit 2; }
done
PY=""
for candidate in /usr/bin/python3 python3; do
  "${candidate}" -c "import numpy" 2>/dev/null && { PY="${candidate}"; break; }
done
[ -n "${PY}" ] || { echo "bench_pcl_baseline.sh: needs a python3 with numpy (apt-get install python3-numpy)" >&2; exit 2; }
mkdir -p "${OUT}"

compare() {  # GT_DIR SWICP_DIR PCL_DIR NAME
  "${PY}" - "$@" <<'PY'
import sys, csv, numpy as np
def load(p):
    a = np.loadtxt(p).reshape(-1, 3, 4); T = np.tile(np.eye(4), (len(a), 1, 1)); T[:, :3, :] = a; return T
def errors(gt, est):
    t, r = [], []
    for i in range(1, len(gt)):
        E = np.linalg.inv(np.linalg.inv(est[i - 1]) @ est[i]) @ (np.linalg.inv(gt[i - 1]) @ gt[i])
        t.append(np.linalg.norm(E[:3, 3]))
        r.append(np.degrees(np.arccos(np.clip((np.trace(E[:3, :3]) - 1) / 2, -1, 1))))
    return np.array(t), np.array(r)
gt_dir, ours_dir, pcl_dir, name = sys.argv[1:]
gt = load(gt_dir + "/poses.txt")
ot, orr = errors(gt, load(ours_dir + "/poses.txt"))
pt, prr = errors(gt, load(pcl_dir + "/poses.txt"))
ocpu = np.median([float(r["cpu_ms"]) for r in list(csv.DictReader(open(ours_dir + "/frames.csv")))[1:]])
pcpu = np.median(np.loadtxt(pcl_dir + "/cpu_ms.txt")[1:])
print(f"{name:22s} swicp  median {np.median(ot)*100:6.2f} cm {np.median(orr):6.3f} deg  max {ot.max():6.3f} m {orr.max():6.2f} deg  cpu {ocpu:7.1f} ms")
print(f"{'':22s} PCL    median {np.median(pt)*100:6.2f} cm {np.median(prr):6.3f} deg  max {pt.max():6.3f} m {prr.max():6.2f} deg  cpu {pcpu:7.1f} ms")
print(f"{'':22s} ratio PCL/swicp: median error x{np.median(pt)/max(np.median(ot),1e-9):.2f}, CPU x{pcpu/max(ocpu,1e-9):.2f}")
PY
}

echo "machine: $(nproc) cores, $(uptime | sed 's/.*load average/load average/')"
seed=301
for scenario in urban offroad; do
  for rate in 2 10; do
    name="${scenario}_handheld_${rate}hz"
    seq="${OUT}/${name}_s${seed}_f${FRAMES}"
    [ -f "${seq}/poses.txt" ] || "${SIM}" --scenario "${scenario}" --platform handheld --rate "${rate}" \
      --frames "${FRAMES}" --seed "${seed}" --out "${seq}" >/dev/null
    "${ODO}" --sequence "${seq}" --output "${seq}.swicp" --quiet
    "${PCL}" "${seq}" "${seq}.pcl"
    compare "${seq}" "${seq}.swicp" "${seq}.pcl" "${name}"
    seed=$((seed + 1))
  done
done
echo "after: $(uptime | sed 's/.*load average/load average/')"
