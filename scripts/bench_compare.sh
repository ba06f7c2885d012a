#!/usr/bin/env bash
# Per-frame CPU time of two swicp_odometry builds on the same sequences, run alternately (A B A B ...)
# so that machine load hits both alike; prints each build's median and mean cpu_ms per sequence and the ratios B/A.
# Usage: scripts/bench_compare.sh BUILD_A BUILD_B [ROUNDS] [SEQUENCE...]
#   default sequences: a simulated 100-frame urban hdl64 sequence (KITTI-size scans, seed 11) and the
#   six real KITTI scans of ../shared/data when present. ROUNDS (default 3) runs per build and sequence.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ $# -ge 2 ] || { echo "usage: $0 BUILD_A BUILD_B [ROUNDS] [SEQUENCE...]" >&2; exit 2; }
A="$1"; B="$2"; ROUNDS="${3:-3}"; shift $(( $# >= 3 ? 3 : 2 ))
for build in "${A}" "${B}"; do
  [ -x "${build}/apps/swicp_odometry" ] && ls "${build}"/plugins/libswicp_plugin_*.so >/dev/null 2>&1 ||
    { echo "bench_compare.sh: ${build}: build swicp_odometry_cli and the swicp_plugin_* targets first" >&2; exit 2; }
done
OUT="$(mktemp -d)"; trap 'rm -rf "${OUT}"' EXIT
sequences=("$@")
if [ ${#sequences[@]} -eq 0 ]; then
  "${B}/apps/swicp_simulate" --scenario urban --frames 100 --seed 11 --sensor hdl64 --out "${OUT}/urban_hdl64" >/dev/null
  sequences=("${OUT}/urban_hdl64")
  KITTI="${ROOT}/../shared/data/kitti_hdl64_6frames/sequences/00"
  [ -d "${KITTI}" ] && sequences+=("${KITTI}")
fi
cpu_stats() {  # frames.csv files -> "median mean" cpu_ms over all their registered frames (frame 0 skipped)
  python3 - "$@" <<'PY'
import csv, sys
ms = sorted(float(r["cpu_ms"]) for f in sys.argv[1:] for r in list(csv.DictReader(open(f)))[1:])
print(f"{ms[len(ms) // 2]:.2f} {sum(ms) / len(ms):.2f}")
PY
}
echo "machine: $(nproc) cores, $(uptime | sed 's/.*load average/load average/')"; echo "A = ${A}, B = ${B}"
for seq in "${sequences[@]}"; do
  for round in $(seq 1 "${ROUNDS}"); do
    for side in A B; do
      build="${A}"; [ "${side}" = B ] && build="${B}"
      "${build}/apps/swicp_odometry" --sequence "${seq}" --threads 1 --output "${OUT}/${side}_${round}" --quiet >/dev/null
    done
  done
  read -r a a_mean <<<"$(cpu_stats "${OUT}"/A_*/frames.csv)"
  read -r b b_mean <<<"$(cpu_stats "${OUT}"/B_*/frames.csv)"
  name="${seq#"${OUT}"/}"; [ "${name}" = "${seq}" ] && name="$(basename "$(dirname "${seq}")")/$(basename "${seq}")"
  # The median is a steady frame; the mean also carries the rare expensive ones (searches, map resets).
  printf '%-32s median A %8s ms  B %8s ms  B/A %s   mean A %8s ms  B %8s ms  B/A %s\n' "${name}" "${a}" "${b}" \
    "$(python3 -c "print(f'{${b} / ${a}:.3f}')")" "${a_mean}" "${b_mean}" "$(python3 -c "print(f'{${b_mean} / ${a_mean}:.3f}')")"
  rm -rf "${OUT}"/A_* "${OUT}"/B_*
done
