"""scripts/frame_realism.py: the measurement behind the simulator's os1-64 beam table and the roughness
comparison in docs/simulator.md, on the real RELLIS-3D frame and on a simulated one."""
import json
import subprocess
import sys

from conftest import SOURCE_DIR, run_app, shared

SCRIPT = SOURCE_DIR / "scripts" / "frame_realism.py"


def describe(*frames):
    out = subprocess.run([sys.executable, str(SCRIPT), "--json", *map(str, frames)], capture_output=True,
                         text=True, check=True)
    return json.loads(out.stdout)


def test_the_real_rellis_frame_is_read_column_major_with_its_labels():
    frame = shared("rellis3d_frame104/sequences/00000/velodyne/000104.bin")
    report = describe(frame)[0]
    beams = report["beams"]
    assert beams["layout"] == "columns"
    assert beams["fov_deg"] == [-16.44, 17.02]
    # Sky above open ground: 41 % of the rays return nothing.
    assert 0.55 < beams["returned_fraction"] < 0.65
    classes = report["classes"]
    assert {"3", "4", "19", "23"} <= set(classes)  # grass, tree, bush, concrete (JSON keys are strings)
    # A concrete pad is flatter than grass, grass flatter than trees.
    assert classes["23"]["roughness_m"] < classes["3"]["roughness_m"] < classes["4"]["roughness_m"]


def test_a_simulated_offroad_frame_has_the_measured_field_of_view(tmp_path):
    run_app("swicp_simulate", "--scenario", "offroad", "--frames", 1, "--seed", 4, "--labels", "gt",
            "--out", tmp_path / "off")
    report = describe(tmp_path / "off" / "os1_cloud_node_kitti_bin" / "000000.bin")[0]
    assert report["beams"]["layout"] == "rings"
    assert report["beams"]["fov_deg"] == [-16.44, 17.02]
    assert report["classes"]["3"]["sampled"] > 100  # grass, 3-15 m from the sensor


def test_a_truncated_frame_is_a_one_line_error_naming_it(tmp_path):
    bad = tmp_path / "velodyne" / "000000.bin"
    bad.parent.mkdir()
    bad.write_bytes(b"\0" * 20)
    out = subprocess.run([sys.executable, str(SCRIPT), str(bad)], capture_output=True, text=True)
    assert out.returncode != 0
    assert out.stderr.strip() == f"frame_realism: {bad}: size 20 bytes is not a positive multiple of 16"
