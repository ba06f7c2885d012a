"""swicp.register: SemanticICP on numpy clouds, with uniform weights, a config's plugins, or a Python
weight function; exceptions from the function propagate; the GIL is released while aligning."""
import threading
import time

import numpy as np
import pytest

import swicp
from conftest import DEFAULT_CONFIG

OFFSET = np.array([0.30, -0.20, 0.05])


def corner(step=0.1, size=40):
    """Floor and two walls (x = 0, y = 0): every direction is constrained."""
    i, j = np.meshgrid(np.arange(size) * step, np.arange(size) * step)
    i, j = i.ravel(), j.ravel()
    zero = np.zeros_like(i)
    floor = np.stack([i, j, zero], 1)
    wall_y = np.stack([i, zero, j * 0.5 + 0.1], 1)
    wall_x = np.stack([zero, j, i * 0.5 + 0.1], 1)
    return np.concatenate([floor, wall_y, wall_x]).astype(np.float32)


@pytest.fixture(scope="module")
def clouds():
    target = corner()
    source = (target - OFFSET).astype(np.float32)  # the source seen from a sensor displaced by OFFSET
    return source, target


def test_recovers_a_known_offset(clouds):
    source, target = clouds
    transform, report = swicp.register(source, target, max_correspondence_distance=1.0)
    assert transform.shape == (4, 4) and transform.dtype == np.float64
    np.testing.assert_allclose(transform[:3, 3], OFFSET, atol=1e-3)
    np.testing.assert_allclose(transform[:3, :3], np.eye(3), atol=1e-4)
    assert report["converged"] and report["failure"] == "" and report["failure_reason"] == "none"
    assert report["correspondences"] > 1000 and not report["degenerate"]
    assert report["pairs"].shape == (report["correspondences"], 2)
    assert report["weights"].shape == (report["correspondences"],)


def test_a_guess_is_where_the_search_starts(clouds):
    source, target = clouds
    guess = np.eye(4)
    guess[:3, 3] = OFFSET + 0.02
    transform, _ = swicp.register(source, target, guess=guess, max_iterations=1, translation_tolerance=0,
                                  rotation_tolerance=0)
    assert np.linalg.norm(transform[:3, 3] - OFFSET) < 0.02


def test_weight_function_gets_the_batch_as_numpy_views(clouds):
    source, target = clouds
    batches = []

    def uniform(batch):
        batches.append({k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in batch.items()})
        assert not batch["residual"].flags.writeable
        return np.ones(batch["count"], dtype=np.float32)

    labels = np.full(len(source), 40, np.uint32)  # road
    transform, report = swicp.register(source, target, weights=uniform, source_labels=labels)
    reference, _ = swicp.register(source, target, source_labels=labels)
    np.testing.assert_array_equal(transform, reference)  # weight 1 everywhere == no weight function
    first = batches[0]
    n = first["count"]
    assert n > 1000 and first["iteration"] == 0 and len(batches) == report["iterations"]
    assert first["source_xyz"].shape == (n, 3) and first["source_xyz"].dtype == np.float32
    assert first["target_normal"].shape == (n, 3)
    np.testing.assert_allclose(np.linalg.norm(first["target_normal"], axis=1), 1.0, atol=1e-4)
    assert set(first["source_label"]) == {40} and first["source_label"].dtype == np.uint32
    # The residual is n·(T p − q), as the plugin ABI documents.
    expected = np.sum(first["target_normal"] * (first["source_xyz"] - first["target_xyz"]), axis=1)
    np.testing.assert_allclose(first["residual"], expected, atol=1e-5)
    np.testing.assert_allclose(first["squared_distance"],
                               np.sum((first["source_xyz"] - first["target_xyz"]) ** 2, axis=1), rtol=1e-4,
                               atol=1e-7)


def test_weights_steer_the_solution(clouds):
    source, target = clouds
    # Ignore the wall x = 0: x is then unconstrained and stays at the guess (degenerate direction held).
    transform, report = swicp.register(
        source, target, weights=lambda b: (np.abs(b["target_normal"][:, 0]) < 0.5).astype(np.float32))
    assert report["degenerate"]
    assert abs(transform[0, 3]) < 1e-3
    np.testing.assert_allclose(transform[1:3, 3], OFFSET[1:], atol=2e-3)


def test_zero_weights_fail_the_registration(clouds):
    source, target = clouds
    transform, report = swicp.register(source, target, weights=lambda b: np.zeros(b["count"]))
    assert not report["converged"] and report["failure"]
    assert report["failure_reason"] == "too_few_correspondences"  # zero weights leave no correspondence
    np.testing.assert_array_equal(transform, np.eye(4))


def test_exception_in_weight_function_propagates(clouds):
    source, target = clouds

    class PolicyError(Exception):
        pass

    def broken(batch):
        if batch["iteration"] == 2:
            raise PolicyError("iteration two")
        return np.ones(batch["count"])

    with pytest.raises(PolicyError, match="iteration two"):
        swicp.register(source, target, weights=broken)


@pytest.mark.parametrize("result, error, text", [
    (lambda n: np.ones(n - 1), ValueError, r"returned \d+ weights in 1 dimension\(s\) for \d+ correspondences"),
    (lambda n: -np.ones(n), ValueError, r"weight 0 is -1.000000 \(weights must be finite and >= 0\)"),
    (lambda n: "heavy", TypeError, r"must return a numeric array"),
])
def test_bad_weights_raise(clouds, result, error, text):
    source, target = clouds
    with pytest.raises(error, match=text):
        swicp.register(source, target, weights=lambda b: result(b["count"]))


def test_config_weights_run_the_plugins(clouds):
    source, target = clouds
    labels = np.full(len(source), 50, np.uint32)  # building
    transform, report = swicp.register(source, target, weights=str(DEFAULT_CONFIG), source_labels=labels,
                                       target_labels=labels)
    np.testing.assert_allclose(transform[:3, 3], OFFSET, atol=2e-3)
    assert 0 < report["weight_sum"] < report["correspondences"]  # the robust kernel < 1 on residuals


def test_bad_inputs(clouds):
    source, target = clouds
    with pytest.raises(ValueError, match=r"source: expected an N×3"):
        swicp.register(source[:, :2], target)
    with pytest.raises(ValueError, match=r"target_labels: expected"):
        swicp.register(source, target, target_labels=np.zeros(3, np.uint32))
    with pytest.raises(TypeError, match="weights: expected a callable"):
        swicp.register(source, target, weights=42)
    with pytest.raises(ValueError, match=r"guess: expected a 4×4"):
        swicp.register(source, target, guess=np.eye(3))


def test_gil_is_released_while_aligning():
    rng = np.random.default_rng(1)
    target = (corner(step=0.02, size=120) + rng.normal(scale=0.002, size=(3 * 120 * 120, 3))).astype(np.float32)
    source = (target - OFFSET).astype(np.float32)
    kwargs = dict(max_iterations=40, translation_tolerance=0, rotation_tolerance=0)
    start = time.perf_counter()
    swicp.register(source, target, **kwargs)
    alone = time.perf_counter() - start
    assert alone > 0.05, "the alignment is too quick to tell"

    worker = threading.Thread(target=swicp.register, args=(source, target), kwargs=kwargs)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    gaps = np.diff(ticks)
    # With the GIL held for the whole alignment this loop would stall for about `alone` seconds.
    assert len(ticks) > 10 and gaps.max() < 0.5 * alone
