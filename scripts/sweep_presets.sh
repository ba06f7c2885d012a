#!/usr/bin/env bash
# How default.ini is chosen: every weighting config of a dataset folder on simulated *training* seeds
# (never the seeds the results and the demo report), scored by the mean KITTI translational error.
# A thin caller of swicp_sweep (docs/sweep.md), kept for the commands quoted in docs/results.md.
#
# Usage: scripts/sweep_presets.sh [BUILD_DIR] [FRAMES] [SEED ...]
#        (defaults: build/release, 300 frames, seeds 21 22 23; report seeds 7 and 101 are refused)
# Env:   SWICP_SWEEP_OUT (default BUILD_DIR/sweep), SWICP_SWEEP_SCENARIOS (default "urban offroad"),
#        SWICP_SWEEP_JOBS (odometry runs in parallel, default 2), SWICP_SWEEP_SENSOR (default: the
#        scenario's own sensor, hdl64 / os1-64).
# Writes OUT/report/report.md (per-seed tables, the config chosen per scenario) and OUT/report/runs.csv.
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
SWEEP="${BUILD}/apps/swicp_sweep"
[ -x "${SWEEP}" ] || { echo "sweep_presets.sh: ${SWEEP} not built (build ${BUILD})" >&2; exit 2; }
OUT="${SWICP_SWEEP_OUT:-${BUILD}/sweep}"
sensor="${SWICP_SWEEP_SENSOR:+:sensor=${SWICP_SWEEP_SENSOR}}"
specs=()
for scenario in ${SWICP_SWEEP_SCENARIOS:-urban offroad}; do specs+=("sim:${scenario}:frames=${FRAMES}${sensor}"); done
# default.ini is the outcome of this sweep, not a candidate; both dataset folders hold the same names.
configs=()
for config in "${ROOT}"/configs/semantickitti/*.ini; do
  name="$(basename "${config}" .ini)"
  [ "${name}" = default ] || configs+=("${name}")
done
seeds="$(IFS=,; echo "${SEEDS[*]}")"
exec "${SWEEP}" all "${OUT}" --sequences "${specs[@]}" --configs "${configs[@]}" --seeds "${seeds}" \
  --cache "${OUT}/seq" -j "${SWICP_SWEEP_JOBS:-2}" --train-seeds "${seeds}" --no-plots
