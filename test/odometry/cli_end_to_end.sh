#!/usr/bin/env bash
# End-to-end through both apps: a short simulated urban vlp32 sequence, swicp_odometry with the
# default config, then checks on the outputs. Bound: the pipeline reaches ~1 cm ATE on such runs
# (docs/results.md); 0.15 m leaves room for simulator changes while still catching a broken pipeline
# (a wrong frame convention or a stuck pose gives metres).
set -euo pipefail
BIN="$1"; WORK="$2"
rm -rf "${WORK}"; mkdir -p "${WORK}"
"${BIN}/swicp_simulate" --scenario urban --frames 30 --seed 5 --sensor vlp32 --labels gt --out "${WORK}/seq" >/dev/null
"${BIN}/swicp_odometry" --sequence "${WORK}/seq" --output "${WORK}/out" --threads 2 --quiet
for f in poses.txt poses_lidar.txt poses_tum.txt frames.csv metrics.json trajectory.svg; do
  [ -s "${WORK}/out/${f}" ] || { echo "missing ${f}"; exit 1; }
done
[ "$(wc -l < "${WORK}/out/poses.txt")" -eq 30 ] || { echo "poses.txt: wrong line count"; exit 1; }
python3 - "${WORK}/out/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
ate = m["ate"]["position_m"]["rmse"]
print(f"ATE rmse {ate:.4f} m")
sys.exit(0 if ate < 0.15 else 1)
PY
# Interrupted run: kill after a few frames; what was written must stay parseable (whole lines).
"${BIN}/swicp_odometry" --sequence "${WORK}/seq" --output "${WORK}/killed" --quiet &
pid=$!
for _ in $(seq 100); do [ -s "${WORK}/killed/poses.txt" ] && break; sleep 0.1; done
kill -9 "${pid}" 2>/dev/null || true
wait "${pid}" 2>/dev/null || true
python3 - "${WORK}/killed" <<'PY'
import csv, sys
d = sys.argv[1]
poses = [l.split() for l in open(f"{d}/poses.txt")]
assert all(len(p) == 12 and all(float(x) == float(x) for x in p) for p in poses), "bad pose line"
rows = list(csv.DictReader(open(f"{d}/frames.csv")))
assert len(rows) >= len(poses) - 1, "frames.csv behind poses.txt"
print(f"killed run: {len(poses)} complete pose lines, {len(rows)} frame rows")
PY
echo "end-to-end OK"
