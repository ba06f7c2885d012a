#!/usr/bin/env bash
# How default.ini is chosen: every weighting config of a dataset folder on simulated *training* seeds
# (never the seeds the results and the demo report), scored by the mean KITTI translational error.
#
# Usage: scripts/sweep_presets.sh [BUILD_DIR] [FRAMES] [SEED ...]
#        (defaults: build/release, 300 frames, seeds 21 22 23; report seeds 7 and 101 are refused)
# Env:   SWICP_SWEEP_OUT (default BUILD_DIR/sweep), SWICP_SWEEP_SCENARIOS (default "urban offroad"),
#        SWICP_SWEEP_JOBS (odometry runs in parallel, default 2), SWICP_SWEEP_SENSOR (default: the
#        scenario's own sensor, hdl64 / os1-64).
# Writes OUT/summary.csv (scenario, seed, config, t_err %, r_err, RPE, ATE, fallbacks) and prints, per
# scenario, each config's mean and worst t_err over the seeds and the winner.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-${ROOT}/build/release}"
FRAMES="${2:-300}"
shift $(( $# > 2 ? 2 : $# ))
SEEDS=("$@")
[ ${#SEEDS[@]} -gt 0 ] || SEEDS=(21 22 23)
for s in "${SEEDS[@]}"; do
  if [ "${s}" = 7 ] || [ "${s}" = 101 ]; then
    echo "sweep_presets.sh: seed ${s} is a report seed (demo, docs/results.md); choose training seeds" >&2
    exit 2
  fi
done
OUT="${SWICP_SWEEP_OUT:-${BUILD}/sweep}"
SCENARIOS=(${SWICP_SWEEP_SCENARIOS:-urban offroad})
JOBS="${SWICP_SWEEP_JOBS:-2}"
SIM="${BUILD}/apps/swicp_simulate"
ODO="${BUILD}/apps/swicp_odometry"
for exe in "${SIM}" "${ODO}"; do
  [ -x "${exe}" ] || { echo "sweep_presets.sh: ${exe} not built (run scripts/test.sh or build ${BUILD})" >&2; exit 2; }
done
mkdir -p "${OUT}"

dataset_of() { [ "$1" = offroad ] && echo rellis3d || echo semantickitti; }

jobs_file="${OUT}/jobs.txt"
: > "${jobs_file}"
for scenario in "${SCENARIOS[@]}"; do
  dataset="$(dataset_of "${scenario}")"
  for seed in "${SEEDS[@]}"; do
    seq="${OUT}/seq/${scenario}_s${seed}_f${FRAMES}"
    if [ ! -f "${seq}/poses.txt" ]; then
      echo "sweep: simulating ${scenario} seed ${seed} (${FRAMES} frames)"
      sensor_args=()
      [ -n "${SWICP_SWEEP_SENSOR:-}" ] && sensor_args=(--sensor "${SWICP_SWEEP_SENSOR}")
      "${SIM}" --scenario "${scenario}" --frames "${FRAMES}" --seed "${seed}" "${sensor_args[@]}" --out "${seq}" >/dev/null
    fi
    for config in "${ROOT}/configs/${dataset}"/*.ini; do
      name="$(basename "${config}" .ini)"
      [ "${name}" = default ] && continue  # default.ini is the outcome of this sweep, not a candidate
      echo "${seq} ${config} ${OUT}/runs/${scenario}_s${seed}_${name}" >> "${jobs_file}"
    done
  done
done

echo "sweep: $(wc -l < "${jobs_file}") odometry runs, ${JOBS} at a time"
# shellcheck disable=SC2016
xargs -P "${JOBS}" -L 1 sh -c '[ -f "$3/metrics.json" ] || "$0" --sequence "$1" --config "$2" --output "$3" --threads 1 --quiet' \
  "${ODO}" < "${jobs_file}"

python3 - "${OUT}" <<'PY'
import csv, json, os, re, statistics, sys
out = sys.argv[1]
rows = []
for name in sorted(os.listdir(os.path.join(out, "runs"))):
    m = re.fullmatch(r"(.+)_s(\d+)_(.+)", name)
    d = os.path.join(out, "runs", name)
    if not m or not os.path.exists(os.path.join(d, "metrics.json")):
        continue
    js = json.load(open(os.path.join(d, "metrics.json")))
    k = js.get("kitti", {})
    if not k.get("has_segments"):
        continue
    frames = list(csv.DictReader(open(os.path.join(d, "frames.csv"))))
    rows.append(dict(scenario=m.group(1), seed=int(m.group(2)), config=m.group(3),
                     t_err=k["translation_percent"], r_err=k["rotation_deg_per_100m"],
                     rpe=js["rpe"]["translation_m"]["rmse"], ate=js["ate"]["position_m"]["rmse"],
                     fallbacks=sum(int(f["fallback"]) for f in frames)))
with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()) if rows else ["scenario"])
    w.writeheader()
    w.writerows(rows)
for scenario in sorted({r["scenario"] for r in rows}):
    mine = [r for r in rows if r["scenario"] == scenario]
    seeds = sorted({r["seed"] for r in mine})
    print(f"\n{scenario}: seeds {seeds}; t_err % per seed, mean, worst; mean ATE m")
    score = {}
    for config in sorted({r["config"] for r in mine}):
        c = [r for r in mine if r["config"] == config]
        by_seed = {r["seed"]: r["t_err"] for r in c}
        if len(by_seed) != len(seeds):
            continue
        score[config] = statistics.mean(by_seed.values())
        cells = " ".join(f"{by_seed[s]:7.3f}" for s in seeds)
        print(f"  {config:<12} {cells}   mean {score[config]:7.3f}   worst {max(by_seed.values()):7.3f}"
              f"   ATE {statistics.mean(r['ate'] for r in c):6.3f}")
    if score:
        best = min(score, key=score.get)
        print(f"  -> lowest mean t_err: {best}")
PY
echo "sweep: table in ${OUT}/summary.csv"
