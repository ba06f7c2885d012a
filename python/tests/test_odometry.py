"""swicp.Odometry against swicp_odometry built from the same tree: same poses (byte for byte in the
written files), same per-frame diagnostics, and the CLI's error messages."""
import csv

import numpy as np
import pytest

import swicp
from conftest import DEFAULT_CONFIG, run_app, shared


def run_python(dataset, **kwargs):
    """The Python equivalent of `swicp_odometry --sequence DATASET`: what the runner does per frame."""
    odometry = swicp.Odometry(str(DEFAULT_CONFIG), ontology=dataset.ontology,
                              initial_pose=dataset.lidar_poses[0], **kwargs)
    rows = []
    for frame in dataset:
        odometry.register_frame(frame.points, frame.labels, frame.probs, frame.times, stamp=frame.stamp,
                                frame=frame.index)
        rows.append(odometry.last_frame)
    return odometry, rows


@pytest.fixture(scope="module")
def cli_output(small_sequence, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    run_app("swicp_odometry", "--sequence", small_sequence.path, "--config", DEFAULT_CONFIG, "--output", out,
            "--quiet")
    return out


@pytest.fixture(scope="module")
def python_run(small_sequence):
    return run_python(small_sequence)


def test_poses_equal_swicp_odometry_byte_for_byte(small_sequence, python_run, cli_output, tmp_path):
    odometry, _ = python_run
    assert odometry.poses.shape == (len(small_sequence), 4, 4)
    swicp.io.write_kitti_poses(tmp_path / "lidar.txt", odometry.poses)
    swicp.io.write_kitti_poses(tmp_path / "gt.txt", small_sequence.to_gt_frame(odometry.poses))
    assert (tmp_path / "lidar.txt").read_text() == (cli_output / "poses_lidar.txt").read_text()
    assert (tmp_path / "gt.txt").read_text() == (cli_output / "poses.txt").read_text()
    # The run is not trivial: the vehicle moved and most frames were registered.
    assert np.linalg.norm(odometry.poses[-1][:3, 3]) > 5.0


def test_last_frame_has_the_frames_csv_columns_and_values(python_run, cli_output):
    _, rows = python_run
    with open(cli_output / "frames.csv") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames
        cli_rows = list(reader)
    assert list(rows[-1].keys())[: len(header)] == header
    assert len(rows) == len(cli_rows)
    timing = {"runtime_ms", "cpu_ms"}
    for mine, theirs in zip(rows, cli_rows):
        for column in header:
            if column in timing:
                continue
            value = mine[column]
            if isinstance(value, str):
                assert value == theirs[column]
            elif isinstance(value, bool):
                assert int(value) == int(theirs[column]), column
            else:  # the CSV keeps 6 significant digits
                assert value == pytest.approx(float(theirs[column]), rel=1e-5, abs=1e-9), column
    assert sum(1 for r in rows if not r["fallback"]) >= len(rows) - 3


def test_reported_weight_state_is_in_last_frame_as_in_frames_csv(small_sequence, tmp_path):
    """adaptive_class_weight reports its lambda per category: the same columns and values in both."""
    config = DEFAULT_CONFIG.parent / "adaptive.ini"
    run_app("swicp_odometry", "--sequence", small_sequence.path, "--config", config, "--output", tmp_path, "--quiet")
    with open(tmp_path / "frames.csv") as f:
        cli_rows = list(csv.DictReader(f))
    state = [c for c in cli_rows[0] if c.startswith("adaptive_class_weight.lambda_")]
    assert len(state) == 7
    odometry = swicp.Odometry(str(config), ontology=small_sequence.ontology,
                              initial_pose=small_sequence.lidar_poses[0])
    for frame, theirs in zip(small_sequence, cli_rows):
        odometry.register_frame(frame.points, frame.labels, frame.probs, frame.times, stamp=frame.stamp,
                                frame=frame.index)
        for column in state:
            assert odometry.last_frame[column] == pytest.approx(float(theirs[column]), rel=1e-5), column
    assert any(float(cli_rows[-1][c]) != 1.0 for c in state)  # the weights did adapt


def test_reset_reproduces_the_run(small_sequence, python_run):
    odometry = swicp.Odometry(str(DEFAULT_CONFIG), initial_pose=small_sequence.lidar_poses[0])
    frames = [small_sequence[i] for i in range(6)]
    first = [odometry.register_frame(f.points, f.labels, f.probs, f.times, stamp=f.stamp) for f in frames]
    assert len(odometry) == 6
    odometry.reset()
    assert len(odometry) == 0 and odometry.last_frame is None
    second = [odometry.register_frame(f.points, f.labels, f.probs, f.times, stamp=f.stamp) for f in frames]
    np.testing.assert_array_equal(np.array(first), np.array(second))
    np.testing.assert_array_equal(np.array(first), python_run[0].poses[:6])


def test_threads_do_not_change_poses(small_sequence, python_run):
    odometry = swicp.Odometry(str(DEFAULT_CONFIG), threads=2, initial_pose=small_sequence.lidar_poses[0])
    for frame in list(small_sequence)[:8]:
        odometry.register_frame(frame.points, frame.labels, frame.probs, frame.times, stamp=frame.stamp)
    np.testing.assert_array_equal(odometry.poses, python_run[0].poses[:8])


def test_overrides_reach_the_pipeline(small_sequence):
    odometry = swicp.Odometry(overrides={"registration.max_iterations": 1, "odometry.deskew": False})
    for frame in list(small_sequence)[:4]:
        odometry.register_frame(frame.points, frame.labels, frame.probs)
        # A run that hits the cap continues once before it is searched (docs/config.md, "Recovery search").
        assert odometry.last_frame["iterations"] <= 2
    assert odometry.config_file.endswith("semantickitti/default.ini")


def test_unknown_config_key_raises_the_cli_message(small_sequence, tmp_path):
    with pytest.raises(swicp.Error) as error:
        swicp.Odometry(str(DEFAULT_CONFIG), overrides={"odometry.max_rnage": 80})
    cli = run_app("swicp_odometry", "--sequence", small_sequence.path, "--config", DEFAULT_CONFIG,
                  "--output", tmp_path, "--set", "odometry.max_rnage=80", check=False)
    assert cli.returncode == 1
    assert cli.stderr.strip() == "swicp_odometry: " + str(error.value)
    assert "max_range" in str(error.value)  # the suggestion


def test_bad_value_and_missing_config_raise_swicp_error():
    with pytest.raises(swicp.Error, match="min_range"):
        swicp.Odometry(overrides={"odometry.min_range": "near"})
    with pytest.raises(swicp.Error, match="config file not found"):
        swicp.Odometry("no/such/config.ini")
    assert issubclass(swicp.Error, RuntimeError)


def test_map_points_hold_the_scans_labels(small_sequence):
    odometry = swicp.Odometry()
    frame = small_sequence[0]
    odometry.register_frame(frame.points, frame.labels, frame.probs)
    points, labels = odometry.map_points()
    assert points.dtype == np.float32 and points.ndim == 2 and points.shape[1] == 3
    assert labels.dtype == np.uint32 and labels.shape == (points.shape[0],)
    assert 100 < points.shape[0] < frame.points.shape[0]  # a voxel subset of the first scan
    assert set(np.unique(labels)) <= set(np.unique(frame.labels))


def test_python_weight_function_drives_the_pipeline(small_sequence):
    seen = []

    def zero(batch):
        seen.append(batch["count"])
        return np.zeros(batch["count"], dtype=np.float32)

    odometry = swicp.Odometry(weights=zero)
    for frame in list(small_sequence)[:3]:
        odometry.register_frame(frame.points, frame.labels, frame.probs)
    assert seen and max(seen) > 0
    # All weights zero: the frame cannot be registered and falls back to the prediction.
    assert odometry.last_frame["fallback"]
    assert odometry.last_frame["fallback_reason"] == "too_few_correspondences"


def test_exception_in_weight_function_reaches_register_frame(small_sequence):
    class Boom(Exception):
        pass

    def explode(batch):
        raise Boom("policy bug")

    odometry = swicp.Odometry(weights=explode)
    frames = list(small_sequence)[:2]
    odometry.register_frame(frames[0].points)  # the first frame only builds the map: no ICP
    with pytest.raises(Boom, match="policy bug"):
        odometry.register_frame(frames[1].points)
    assert len(odometry) == 2 and odometry.last_frame["fallback_reason"] == "weight_error"


def _rotation(rotvec):
    angle = np.linalg.norm(rotvec)
    k = np.array([[0, -rotvec[2], rotvec[1]], [rotvec[2], 0, -rotvec[0]], [-rotvec[1], rotvec[0], 0]]) / angle
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def test_first_registration_searches_even_when_icp_converges_to_a_wrong_minimum():
    # The RELLIS-3D frame against itself from 0.99 m / 14.8 deg: with 60 iterations ICP from the standing
    # start converges 1.0 m / 9.4 deg off. With no recent frames to compare with, that result cannot
    # look poorly supported; the first registration therefore always runs the recovery search.
    frame = swicp.datasets.open(shared("rellis3d_frame104/sequences/00000"))[0]
    offset = np.eye(4)
    offset[:3, :3] = _rotation(np.array([0.1883, -0.0915, 0.1521]))
    offset[:3, 3] = [-0.271, -0.746, 0.586]
    to_sensor = np.linalg.inv(offset)
    moved = (frame.points[:, :3].astype(np.float64) @ to_sensor[:3, :3].T + to_sensor[:3, 3]).astype(np.float32)
    odo = swicp.Odometry(str(DEFAULT_CONFIG.parent.parent / "rellis3d" / "default.ini"),
                         {"registration.max_iterations": "60"})
    odo.register_frame(frame.points, frame.labels, frame.probs)
    error = to_sensor @ odo.register_frame(moved, frame.labels, frame.probs)
    assert np.linalg.norm(error[:3, 3]) < 0.02, odo.last_frame["hypothesis"]


def test_pseudo_classes_label_a_cloud_with_the_ontologys_classes():
    rng = np.random.default_rng(5)
    ground = np.c_[rng.uniform(-10, 10, (4000, 2)), rng.normal(0, 0.005, 4000)]
    wall = np.c_[np.full(2000, 6.0) + rng.normal(0, 0.005, 2000), rng.uniform(-8, 8, 2000), rng.uniform(0, 5, 2000)]
    points = np.vstack([ground, wall]).astype(np.float32)
    labels, probs = swicp.pseudo_classes(points, 0.3)
    assert labels.shape == (6000,) and labels.dtype == np.uint32 and probs.dtype == np.float32
    assert np.mean(labels[:4000] == 40) > 0.8  # road
    assert np.mean(labels[4000:] == 50) > 0.8  # building
    assert np.all((probs >= 0.5) & (probs <= 0.95))
    with pytest.raises(ValueError):
        swicp.pseudo_classes(points, 0.0)
    rellis, _ = swicp.pseudo_classes(points, 0.3, "rellis3d")
    assert np.mean(rellis[:4000] == 10) > 0.8  # asphalt
