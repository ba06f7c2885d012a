"""swicp.metrics on numpy poses gives what swicp_eval gives on the same files."""
import json

import numpy as np
import pytest

import swicp
from conftest import run_app, shared


def rotation_z(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def drifting_estimate(gt, seed=0):
    """gt with a small accumulated yaw/translation drift and per-pose noise."""
    rng = np.random.default_rng(seed)
    est = gt.copy()
    drift = np.eye(4)
    for k in range(1, len(gt)):
        step = np.eye(4)
        step[:3, :3] = rotation_z(rng.normal(scale=2e-4))
        step[:3, 3] = rng.normal(scale=5e-3, size=3)
        drift = drift @ step
        est[k] = gt[k] @ drift
    return est


@pytest.fixture(scope="module")
def trajectories():
    try:
        gt = swicp.io.read_kitti_poses(shared("kitti_gt_poses/00.txt"))[:700]
    except pytest.skip.Exception:
        # No shared data: a synthetic 1 m/frame drive with a curve, long enough for 100-600 m segments.
        gt = np.tile(np.eye(4), (700, 1, 1))
        heading = np.cumsum(np.full(700, 0.004))
        gt[:, :3, 3] = np.stack([np.cumsum(np.cos(heading)), np.zeros(700), np.cumsum(np.sin(heading))], 1)
    return gt, drifting_estimate(gt)


@pytest.fixture(scope="module")
def cli(trajectories, tmp_path_factory):
    gt, est = trajectories
    root = tmp_path_factory.mktemp("eval")
    swicp.io.write_kitti_poses(root / "gt.txt", gt)
    swicp.io.write_kitti_poses(root / "est.txt", est)
    run_app("swicp_eval", "--gt", root / "gt.txt", "--est", root / "est.txt", "--json", root / "m.json")
    # The files hold rounded numbers: evaluate what swicp_eval read.
    files = swicp.io.read_kitti_poses(root / "gt.txt"), swicp.io.read_kitti_poses(root / "est.txt")
    return json.loads((root / "m.json").read_text()), files


def test_kitti_metric_equals_swicp_eval(cli):
    document, (gt, est) = cli
    mine = swicp.metrics.kitti(gt, est)
    theirs = document["kitti"]
    assert mine["has_segments"] and mine["segment_count"] == theirs["segment_count"] > 0
    assert mine["translation_percent"] == theirs["translation_percent"]
    assert mine["rotation_deg_per_100m"] == theirs["rotation_deg_per_100m"]
    assert mine["per_length"] == theirs["per_length"]
    assert len(mine["segments"]) == mine["segment_count"]
    assert 0 < mine["translation_percent"] < 20


def test_rpe_and_ate_equal_swicp_eval(cli):
    document, (gt, est) = cli
    rpe = swicp.metrics.rpe(gt, est)
    ate = swicp.metrics.ate(gt, est)
    assert rpe["pairs"] == document["rpe"]["pairs"] == len(gt) - 1
    assert rpe["translation_m"] == document["rpe"]["translation_m"]
    assert rpe["rotation_deg"] == document["rpe"]["rotation_deg"]
    assert ate["position_m"] == document["ate"]["position_m"]
    assert rpe["per_frame_translation_m"].shape == (len(gt) - 1,)
    assert ate["per_frame_m"].max() == pytest.approx(ate["position_m"]["max"])
    assert ate["alignment"].shape == (4, 4)


def test_evaluate_is_the_swicp_eval_document(cli):
    document, (gt, est) = cli
    mine = swicp.metrics.evaluate(gt, est)
    for key in ("gt_file", "est_file"):
        document.pop(key)
        mine.pop(key)
    assert mine == document


def test_pose_array_layouts_are_equivalent(trajectories):
    gt, est = trajectories
    reference = swicp.metrics.kitti(gt, est)
    assert swicp.metrics.kitti(gt[:, :3, :], est[:, :3, :]) == reference
    assert swicp.metrics.kitti(gt[:, :3, :].reshape(-1, 12), est[:, :3, :].reshape(-1, 12)) == reference


def test_perfect_estimate_has_zero_error(trajectories):
    gt, _ = trajectories
    assert swicp.metrics.kitti(gt, gt)["translation_percent"] == pytest.approx(0, abs=1e-6)
    assert swicp.metrics.ate(gt, gt)["position_m"]["rmse"] == pytest.approx(0, abs=1e-9)


def test_bad_pose_arrays(trajectories):
    gt, est = trajectories
    with pytest.raises(swicp.Error):
        swicp.metrics.rpe(gt, est[:-1])
    with pytest.raises(ValueError, match=r"est: expected N×4×4, N×3×4 or N×12"):
        swicp.metrics.ate(gt, est[:, :2, :])
    bad = est.copy()
    bad[3, 0, 3] = np.nan
    with pytest.raises(ValueError, match="est: pose 3 has a non-finite entry"):
        swicp.metrics.kitti(gt, bad)
