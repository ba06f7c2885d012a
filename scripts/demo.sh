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

# --- demo job (owned by the odometry engineer): two synthetic sequences x two weightings ---------
SIM="${BIN}/swicp_simulate"
ODO="${BIN}/swicp_odometry"
FRAMES="${SWICP_DEMO_FRAMES:-250}"  # urban: ~113 m, enough for a first 100 m KITTI segment
declare -A DATASET=([urban]=semantickitti [offroad]=rellis3d)

for scenario in urban offroad; do
  if [ ! -d "${OUT}/${scenario}/velodyne" ]; then
    echo "swicp demo: simulating ${FRAMES} ${scenario} frames (seed 7, VLP-32)"
    "${SIM}" --scenario "${scenario}" --frames "${FRAMES}" --seed 7 --sensor vlp32 --out "${OUT}/${scenario}" >/dev/null
  fi
  for preset in uniform default; do
    run="${OUT}/runs/${scenario}_${preset}"
    echo "swicp demo: ${scenario} with configs/${DATASET[$scenario]}/${preset}.ini"
    "${ODO}" --sequence "${OUT}/${scenario}" --config "${SWICP_ROOT}/configs/${DATASET[$scenario]}/${preset}.ini" \
      --output "${run}" --quiet
  done
done

# Side-by-side table from each run's metrics.json and frames.csv (python3 is part of Debian's base).
python3 - "${OUT}/runs" <<'PY'
import csv, json, os, statistics, sys
runs = sys.argv[1]
print()
print(f"{'run':<20} {'t_err %':>8} {'r_err deg/100m':>15} {'RPE m':>8} {'ATE m':>8} {'fallbacks':>9} {'Hz':>7}")
for name in sorted(os.listdir(runs)):
    d = os.path.join(runs, name)
    m = json.load(open(os.path.join(d, "metrics.json")))
    k, rpe, ate = m.get("kitti", {}), m.get("rpe", {}), m.get("ate", {})
    def get(obj, *path):
        for p in path:
            obj = obj.get(p) if isinstance(obj, dict) else None
        return obj
    t = get(k, "translation_percent") if get(k, "has_segments") else None
    r = get(k, "rotation_deg_per_100m") if get(k, "has_segments") else None
    rows = list(csv.DictReader(open(os.path.join(d, "frames.csv"))))
    ms = statistics.median(float(x["runtime_ms"]) for x in rows)
    fb = sum(int(x["fallback"]) for x in rows)
    fmt = lambda v, w, p: f"{v:>{w}.{p}f}" if isinstance(v, (int, float)) else f"{'n/a':>{w}}"
    print(f"{name:<20} {fmt(t,8,2)} {fmt(r,15,3)} {fmt(get(rpe,'translation_m','rmse'),8,3)} "
          f"{fmt(get(ate,'position_m','rmse'),8,3)} {fb:>9} {1000.0/ms:>7.1f}")
print()
print(f"plots: {runs}/<run>/trajectory.svg; per-frame diagnostics: {runs}/<run>/frames.csv")
PY
