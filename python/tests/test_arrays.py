"""How numpy input is checked and converted: shapes, dtypes, non-finite points (dropped, as the file
readers do), label words (low 16 bits, as the .label reader)."""
import numpy as np
import pytest

import swicp


@pytest.fixture(scope="module")
def frames(small_sequence):
    return [small_sequence[i] for i in range(3)]


def run(frames, convert=lambda f: (f.points, f.labels, f.probs)):
    odometry = swicp.Odometry()
    for frame in frames:
        odometry.register_frame(*convert(frame))
    return odometry


def test_float64_points_and_uint16_labels_give_the_same_poses(frames):
    reference = run(frames)
    other = run(frames, lambda f: (f.points.astype(np.float64), f.labels.astype(np.uint16), f.probs))
    np.testing.assert_array_equal(reference.poses, other.poses)
    assert reference.last_frame["weight_structure"] == other.last_frame["weight_structure"]


def test_instance_bits_of_label_words_are_ignored(frames):
    reference = run(frames)
    with_instances = run(frames, lambda f: (f.points, f.labels | np.uint32(7 << 16), f.probs))
    np.testing.assert_array_equal(reference.poses, with_instances.poses)


def test_labels_change_the_weights(frames):
    reference = run(frames)
    unlabelled = run(frames, lambda f: (f.points, None, f.probs))
    assert reference.last_frame["weight_structure"] > 0
    assert unlabelled.last_frame["weight_structure"] == 0  # every point is label 0 (void)


def test_non_finite_points_are_dropped_like_the_readers_do(frames):
    odometry = swicp.Odometry()
    points = frames[0].points.copy()
    points[:10, 0] = np.nan
    points[10:15, 3] = np.inf  # a non-finite intensity too, as readKittiBin
    odometry.register_frame(points, frames[0].labels, frames[0].probs)
    assert odometry.last_frame["points_in"] == len(points) - 15


def test_all_non_finite_points_raise_the_reader_message():
    with pytest.raises(swicp.Error, match=r"^points: all 3 points have non-finite coordinates$"):
        swicp.Odometry().register_frame(np.full((3, 4), np.nan, dtype=np.float32))


@pytest.mark.parametrize("points, error, text", [
    (np.zeros((5, 2), np.float32), ValueError, r"points: expected an N×3 \(x y z\) or N×4 .* got shape \(5, 2\)"),
    (np.zeros(12, np.float32), ValueError, r"got shape \(12,\)"),
    (np.zeros((0, 3), np.float32), ValueError, r"points: empty scan"),
    (np.zeros((5, 3), np.int32), TypeError, r"points: dtype int32 is not a floating-point type"),
    ("not points", TypeError, r"points: dtype <U10 is not a floating-point type"),
])
def test_bad_points(points, error, text):
    with pytest.raises(error, match=text):
        swicp.Odometry().register_frame(points)


def test_nested_lists_are_accepted_as_arrays():
    odometry = swicp.Odometry()
    pose = odometry.register_frame([[1.0, 2.0, 3.0]] * 5)
    np.testing.assert_array_equal(pose, np.eye(4))
    assert odometry.last_frame["fallback_reason"] == "too_few_points"


def test_bad_side_arrays_name_the_argument():
    points = np.random.default_rng(0).normal(size=(50, 4)).astype(np.float32)
    odometry = swicp.Odometry()
    with pytest.raises(ValueError, match=r"labels: expected 50 values \(one per point\), got shape \(49,\)"):
        odometry.register_frame(points, labels=np.zeros(49, np.uint32))
    with pytest.raises(TypeError, match=r"labels: dtype float32 is not an integer type"):
        odometry.register_frame(points, labels=np.zeros(50, np.float32))
    with pytest.raises(ValueError, match=r"labels: point 2 has label -1"):
        odometry.register_frame(points, labels=np.array([0, 0, -1] + [0] * 47))
    probs = np.ones(50, np.float32)
    probs[7] = 1.5
    with pytest.raises(ValueError, match=r"probs: point 7 has probability 1.500000, outside \[0, 1\]"):
        odometry.register_frame(points, probs=probs)
    probs[7] = np.nan
    with pytest.raises(ValueError, match=r"probs: point 7 has probability nan"):
        odometry.register_frame(points, probs=probs)
    times = np.zeros(50, np.float32)
    times[3] = np.inf
    with pytest.raises(ValueError, match=r"times: time of point 3 is not finite"):
        odometry.register_frame(points, times=times)
    with pytest.raises(ValueError, match=r"initial_pose: expected a 4×4 or 3×4 pose matrix"):
        swicp.Odometry(initial_pose=np.eye(3))
    assert len(odometry) == 0  # nothing was registered by the rejected calls
