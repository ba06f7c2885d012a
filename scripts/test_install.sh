#!/usr/bin/env bash
# Packaging test (run by ctest as `install_and_examples`): install the build tree to a temporary
# prefix, build both examples against that install only, and check that
#  1. the out-of-tree verticality plugin loads by config and its weights reach the pipeline: with
#     floor = 1 (the plugin returns exactly 1) the per-category weight mass in frames.csv equals the
#     run without the stage; with floor = 0.2 it is strictly lower;
#  2. examples/pcl_registration recovers a known offset between two PCD files;
#  3. the installed Python package (when built) imports from the prefix and runs the pipeline.
# Usage: scripts/test_install.sh BUILD_DIR
set -euo pipefail
BUILD="$(cd "$1" && pwd)"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="$(mktemp -d)"
trap 'rm -rf "${WORK}"' EXIT
PREFIX="${WORK}/prefix"

cmake --install "${BUILD}" --prefix "${PREFIX}" >/dev/null
for example in weight_plugin pcl_registration; do
  cmake -S "${ROOT}/examples/${example}" -B "${WORK}/${example}" -DCMAKE_PREFIX_PATH="${PREFIX}" \
        -DCMAKE_BUILD_TYPE=Release >"${WORK}/${example}.configure.log" 2>&1 ||
    { cat "${WORK}/${example}.configure.log"; exit 1; }
  cmake --build "${WORK}/${example}" -j "$(nproc)" >"${WORK}/${example}.build.log" 2>&1 ||
    { cat "${WORK}/${example}.build.log"; exit 1; }
done
[ -f "${WORK}/weight_plugin/plugins/libswicp_plugin_verticality_weight.so" ] || { echo "plugin not built"; exit 1; }

# --- 1. the out-of-tree plugin, driven by the installed runner --------------------------------------
"${PREFIX}/bin/swicp_simulate" --scenario urban --frames 12 --sensor vlp32 --seed 11 --out "${WORK}/seq" >/dev/null
base_cfg="${WORK}/base.ini"
sed -e 's/^stages = .*/stages = stability, robust_kernel, semantic_compatibility/' \
    -e '/^\[stage.verticality\]/,$d' "${ROOT}/examples/weight_plugin/verticality.ini" >"${base_cfg}"
run() {  # run NAME CONFIG [extra args]
  local name="$1" cfg="$2"; shift 2
  SWICP_PLUGIN_PATH="${WORK}/weight_plugin/plugins" "${PREFIX}/bin/swicp_odometry" --sequence "${WORK}/seq" \
    --config "${cfg}" --output "${WORK}/out_${name}" --quiet "$@"
}
run base "${base_cfg}"
run neutral "${ROOT}/examples/weight_plugin/verticality.ini" --set stage.verticality.floor=1
run verticality "${ROOT}/examples/weight_plugin/verticality.ini"

# Sum of all weight_* columns over all frames.
mass() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i ~ /^weight_/) cols[i] = 1; next }
           { for (i in cols) s += $i } END { printf "%.9g\n", s }' "$1/frames.csv"
}
weights() { awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i ~ /^weight_/) cols[i] = 1 }
                     { line = ""; for (i = 1; i <= NF; ++i) if (i in cols) line = line $i ","; print line }' "$1/frames.csv"; }
base_mass="$(mass "${WORK}/out_base")"
neutral_mass="$(mass "${WORK}/out_neutral")"
plugin_mass="$(mass "${WORK}/out_verticality")"
echo "weight mass: without stage ${base_mass}, plugin floor=1 ${neutral_mass}, plugin floor=0.2 ${plugin_mass}"
if ! diff <(weights "${WORK}/out_base") <(weights "${WORK}/out_neutral") >/dev/null; then
  echo "FAIL: a plugin returning 1 changed the weight mass"; exit 1
fi
awk -v b="${base_mass}" -v p="${plugin_mass}" 'BEGIN { exit !(b > 0 && p > 0 && p < 0.97 * b) }' ||
  { echo "FAIL: the verticality weights were not applied (mass ${plugin_mass} vs ${base_mass})"; exit 1; }

# --- 2. the PCL example on two PCD files with a known 0.30 m / 0.20 m offset -------------------------
write_pcd() {  # write_pcd FILE DX DY : three orthogonal planes (floor, two walls), 0.1 m grid
  awk -v dx="$2" -v dy="$3" 'BEGIN {
    n = 0
    for (i = 0; i < 40; ++i) for (j = 0; j < 40; ++j) {
      px[n] = i * 0.1; py[n] = j * 0.1; pz[n] = 0; n++          # floor
      px[n] = i * 0.1; py[n] = 0; pz[n] = j * 0.05 + 0.1; n++   # wall y = 0
      px[n] = 0; py[n] = j * 0.1; pz[n] = i * 0.05 + 0.1; n++   # wall x = 0
    }
    print "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1"
    printf "WIDTH %d\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA ascii\n", n, n
    for (k = 0; k < n; ++k) printf "%.4f %.4f %.4f\n", px[k] + dx, py[k] + dy, pz[k]
  }' >"$1"
}
write_pcd "${WORK}/target.pcd" 0 0
write_pcd "${WORK}/source.pcd" -0.30 -0.20
"${WORK}/pcl_registration/register_pcd" "${WORK}/source.pcd" "${WORK}/target.pcd" >"${WORK}/reg.txt"
cat "${WORK}/reg.txt"
# The transform's translation column must be (0.30, 0.20, 0) within 1 mm.
awk '/^transform:/ { row = 0; next } row < 3 && NF == 4 { t[row++] = $4 }
     END { ok = (t[0] - 0.30)^2 < 1e-6 && (t[1] - 0.20)^2 < 1e-6 && t[2]^2 < 1e-6; exit !ok }' "${WORK}/reg.txt" ||
  { echo "FAIL: register_pcd did not recover the offset"; exit 1; }
# --- 3. the Python package, imported from the prefix (when the build has it) -------------------------
python_dir="$(sed -n 's/^SWICP_PYTHON_INSTALL_DIR:STRING=//p' "${BUILD}/CMakeCache.txt")"
python_exe="$(sed -n 's/^Python_EXECUTABLE:FILEPATH=//p' "${BUILD}/CMakeCache.txt")"
if [ -n "${python_dir}" ] && [ -d "${BUILD}/python/swicp" ]; then
  (cd "${WORK}" && PYTHONPATH="${PREFIX}/${python_dir}" SWICP_CONFIG_DIR="${PREFIX}/share/swicp/configs" \
    "${python_exe}" -c '
import sys, swicp
assert swicp.__file__.startswith(sys.argv[1]), swicp.__file__
ds = swicp.datasets.open(sys.argv[2])
odo = swicp.Odometry("configs/semantickitti/default.ini")
for f in (ds[0], ds[1]):
    odo.register_frame(f.points, f.labels, f.probs)
assert odo.config_file.startswith(sys.argv[1]), odo.config_file
print("python: installed swicp registered", len(odo), "frames with", odo.config_file)
' "${PREFIX}" "${WORK}/seq") || { echo "FAIL: the installed Python package does not work"; exit 1; }
fi
echo "install_and_examples: OK"
