"""swicp.datasets and swicp.simulate: frames as numpy arrays equal to the files' contents, reference
poses and calibration, the three layouts, and swicp.simulate == swicp_simulate."""
import filecmp
import pathlib

import numpy as np
import pytest

import swicp
from conftest import run_app, shared


def test_simulated_sequence_layout_and_frames(small_sequence):
    ds = small_sequence
    assert len(ds) == 24 and ds.layout == "kitti" and ds.ontology == "semantickitti"
    assert ds.has_labels and ds.has_probs and not ds.has_times
    assert ds.simulation["frames"] == 24 and ds.simulation["path_length_m"] > 5
    frame = ds[5]
    assert frame.index == 5 and frame.name == "000005" and frame.stamp == pytest.approx(0.5)
    n = len(frame.points)
    assert frame.points.shape == (n, 4) and frame.points.dtype == np.float32
    assert frame.labels.shape == (n,) and frame.labels.dtype == np.uint32
    assert frame.probs.dtype == np.float32 and frame.times is None
    assert [f.index for f in ds] == list(range(24))
    assert ds[-1].index == 23
    with pytest.raises(IndexError):
        ds[24]


def test_frame_arrays_equal_the_files(small_sequence):
    root = pathlib.Path(small_sequence.path)
    frame = small_sequence[3]
    raw = np.fromfile(root / "velodyne" / "000003.bin", dtype=np.float32).reshape(-1, 4)
    np.testing.assert_array_equal(frame.points, raw)  # the simulator writes finite points only
    words = np.fromfile(root / "labels" / "000003.label", dtype=np.uint32)
    np.testing.assert_array_equal(frame.labels, words & 0xFFFF)
    np.testing.assert_array_equal(frame.probs, np.fromfile(root / "probs" / "000003.bin", dtype=np.float32))


def test_side_arrays_are_read_only_views(small_sequence):
    frame = small_sequence[0]
    for array in (frame.labels, frame.probs):
        assert not array.flags.owndata and not array.flags.writeable
    labels = frame.labels
    del frame  # the view keeps the scan alive
    assert labels.sum() > 0 and len(labels) > 1000


def test_reference_poses_and_calibration(small_sequence):
    ds = small_sequence
    root = pathlib.Path(ds.path)
    gt = np.loadtxt(root / "poses.txt").reshape(-1, 3, 4)
    np.testing.assert_array_equal(ds.poses[:, :3, :], gt)
    np.testing.assert_array_equal(swicp.io.read_kitti_poses(root / "poses.txt"), ds.poses)
    tr = ds.calib
    assert tr.shape == (4, 4)
    # The runner's conversion treats Tr as rigid: its inverse is [Rᵀ, −Rᵀt] (KITTI's Tr is orthonormal
    # only to ~1e-7, so a general inverse would differ in the 7th digit).
    tr_inv = np.eye(4)
    tr_inv[:3, :3] = tr[:3, :3].T
    tr_inv[:3, 3] = -tr[:3, :3].T @ tr[:3, 3]
    expected_lidar = tr_inv @ ds.poses @ tr
    np.testing.assert_allclose(ds.lidar_poses, expected_lidar, atol=1e-5)
    np.testing.assert_allclose(ds.to_gt_frame(ds.lidar_poses), ds.poses, atol=1e-5)
    np.testing.assert_allclose(ds.to_lidar_frame(ds.poses), ds.lidar_poses, atol=0)
    np.testing.assert_allclose(ds.times, np.arange(24) * 0.1, atol=1e-9)


def test_simulate_writes_the_same_bytes_as_swicp_simulate(tmp_path):
    swicp.simulate(tmp_path / "py", "highway", frames=3, seed=5, sensor="vlp32", skew=True)
    run_app("swicp_simulate", "--scenario", "highway", "--frames", 3, "--seed", 5, "--sensor", "vlp32", "--skew",
            "--out", tmp_path / "cli")
    py_files = sorted(p.relative_to(tmp_path / "py") for p in (tmp_path / "py").rglob("*") if p.is_file())
    cli_files = sorted(p.relative_to(tmp_path / "cli") for p in (tmp_path / "cli").rglob("*") if p.is_file())
    assert py_files == cli_files and len(py_files) > 10
    _, mismatch, errors = filecmp.cmpfiles(tmp_path / "py", tmp_path / "cli", [str(p) for p in py_files],
                                           shallow=False)
    assert mismatch == [] and errors == []
    frame = swicp.datasets.open(tmp_path / "py")[1]
    assert frame.times is not None and frame.times.dtype == np.float32 and frame.times.max() > 0


def test_simulate_without_point_times_writes_distorted_scans_only(tmp_path):
    with_times = swicp.simulate(tmp_path / "t", "highway", frames=2, seed=5, sensor="vlp32", skew=True)
    without = swicp.simulate(tmp_path / "n", "highway", frames=2, seed=5, sensor="vlp32", skew=True,
                             point_times=False)
    assert without[1].times is None and not (tmp_path / "n" / "point_times").exists()
    np.testing.assert_array_equal(without[1].points, with_times[1].points)
    with pytest.raises(swicp.Error, match="only meaningful with --skew"):
        swicp.simulate(tmp_path / "x", "highway", frames=1, sensor="vlp32", point_times=False)


def test_simulate_checks_arguments_as_the_cli(tmp_path):
    with pytest.raises(swicp.Error, match=r"^--frames: must be at least 1 \(got 0\)$"):
        swicp.simulate(tmp_path / "x", frames=0)
    with pytest.raises(swicp.Error, match=r"--labels: must be 'gt' or 'predicted'"):
        swicp.simulate(tmp_path / "x", frames=1, labels="true")


def test_offroad_simulation_is_a_rellis_folder(tmp_path):
    ds = swicp.simulate(tmp_path / "off", "offroad", frames=2, seed=2, sensor="vlp32")
    assert ds.layout == "rellis" and ds.ontology == "rellis3d" and ds[1].labels is not None


def test_pcd_folder(tmp_path):
    rng = np.random.default_rng(4)
    for k in range(2):
        xyz = rng.uniform(-20, 20, size=(30, 3)).astype(np.float32)
        labels = rng.integers(0, 3, size=30)
        lines = ["VERSION .7", "FIELDS x y z intensity label", "SIZE 4 4 4 4 4", "TYPE F F F F U",
                 "COUNT 1 1 1 1 1", "WIDTH 30", "HEIGHT 1", "VIEWPOINT 0 0 0 1 0 0 0", "POINTS 30", "DATA ascii"]
        lines += [f"{x:.4f} {y:.4f} {z:.4f} 0.5 {label}" for (x, y, z), label in zip(xyz, labels)]
        (tmp_path / f"{k:06d}.pcd").write_text("\n".join(lines) + "\n")
    ds = swicp.datasets.open(tmp_path)
    assert ds.layout == "pcd" and len(ds) == 2 and ds.poses is None and ds.calib is None and ds.times is None
    frame = ds[1]
    assert frame.points.shape == (30, 4) and np.all(frame.points[:, 3] == 0.5)
    np.testing.assert_array_equal(frame.labels, labels)
    # PCD files carry their own fields: arrays with the reader's defaults where a file has none.
    assert np.all(frame.probs == 1) and np.all(frame.times == 0) and frame.stamp is None


def test_open_errors_are_swicp_errors(tmp_path):
    with pytest.raises(swicp.Error, match=str(tmp_path / "nothing")):
        swicp.datasets.open(tmp_path / "nothing")
    (tmp_path / "velodyne").mkdir()
    (tmp_path / "velodyne" / "000000.bin").write_bytes(b"\0" * 10)
    with pytest.raises(swicp.Error, match=r"000000.bin: size 10 bytes"):
        swicp.datasets.open(tmp_path)[0]


def test_real_kitti_scans():
    root = shared("kitti_hdl64_6frames/sequences/00")
    ds = swicp.datasets.open(root)
    assert len(ds) == 6 and ds.layout == "kitti" and not ds.has_labels and ds.poses is None
    assert ds.calib is not None and ds.times is not None and len(ds.times) == 6
    frame = ds[0]
    raw = np.fromfile(root / "velodyne" / "000000.bin", dtype=np.float32).reshape(-1, 4)
    finite = np.all(np.isfinite(raw), axis=1)
    np.testing.assert_array_equal(frame.points, raw[finite])
    assert frame.non_finite_dropped == int((~finite).sum()) and frame.labels is None


def test_real_rellis_frame():
    ds = swicp.datasets.open(shared("rellis3d_frame104/sequences/00000"))
    # Re-packed in SemanticKITTI folders: the folder name makes it RELLIS-3D (docs/datasets.md).
    assert ds.layout == "kitti" and ds.ontology == "rellis3d" and len(ds) == 1
    frame = ds[0]
    assert frame.number == 104 and frame.labels is not None and len(np.unique(frame.labels)) >= 5
