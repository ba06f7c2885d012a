"""Plan expansion, the spec grammar, and the statistics checked against scipy."""
import math
import os
import random

import pytest
import scipy.stats

from conftest import read_jobs
from swicp_sweep import run, simcache, specs, stats
from swicp_sweep.errors import SweepError
from swicp_sweep.plan import parse_seeds

KITTI_05 = os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "data", "kitti_gt_poses", "05.txt")


def test_plan_expands_sequences_seeds_and_configs(sweep_tool, tmp_path):
    sweep = tmp_path / "sweep"
    result = sweep_tool("plan", sweep, "--sequences", "sim:urban:frames=20", "sim:offroad:frames=30:seed=5",
                        "--configs", "uniform", "preset_a+stage.class_weight.category.vehicle=0.2",
                        "--seeds", "21-23", "--set", "odometry.max_iterations=12")
    jobs = read_jobs(sweep)
    # urban: 3 seeds x 2 configs; offroad has its own seed: 1 x 2 configs
    assert len(jobs) == 8, result.stdout
    assert sorted({(j["scenario"], j["seed"]) for j in jobs}) == [
        ("offroad", 5), ("urban", 21), ("urban", 22), ("urban", 23)]
    ids = [j["id"] for j in jobs]
    assert len(set(ids)) == len(ids)
    preset = next(j for j in jobs if j["scenario"] == "offroad" and j["config"].startswith("preset_a"))
    assert preset["config_file"].endswith(os.path.join("rellis3d", "preset_a.ini"))
    assert preset["overrides"] == ["odometry.max_iterations=12", "stage.class_weight.category.vehicle=0.2"]
    urban = next(j for j in jobs if j["scenario"] == "urban" and j["config"] == "uniform")
    assert urban["config_file"].endswith(os.path.join("semantickitti", "uniform.ini"))


def test_plan_errors_are_one_line_and_name_the_problem(sweep_tool, tmp_path):
    cases = [
        (["sim:forest:frames=3"], "unknown scenario 'forest'"),
        (["sim:urban"], "frames="),
        (["sim:urban:frames=x"], "frames= must be a non-negative integer"),
        (["sim:urban:frames=5:colour=red"], "'colour=red' is not key=value"),
        (["/no/such/folder"], "/no/such/folder: not a sequence folder"),
    ]
    for sequences, message in cases:
        result = sweep_tool("plan", tmp_path / "s", "--sequences", *sequences, "--configs", "uniform",
                            "--seeds", "1", check=False)
        assert result.returncode == 2, (sequences, result.stderr)
        assert message in result.stderr and result.stderr.count("\n") == 1, result.stderr
    missing = sweep_tool("plan", tmp_path / "s", "--sequences", "sim:urban:frames=3", "--configs", "nonexistent",
                         "--seeds", "1", check=False)
    assert missing.returncode == 2 and "semantickitti/nonexistent.ini: config not found" in missing.stderr
    twice = sweep_tool("plan", tmp_path / "s", "--sequences", "sim:urban:frames=3", "sim:urban:frames=4",
                       "--configs", "uniform", "--seeds", "1", check=False)
    assert twice.returncode == 2 and "name=LABEL" in twice.stderr


def test_seed_lists_and_ranges():
    assert parse_seeds("21-23,101") == [21, 22, 23, 101]
    with pytest.raises(SweepError):
        parse_seeds("a-3")


def test_length_gives_the_frames_for_one_segment_along_a_kitti_trajectory():
    if not os.path.isfile(KITTI_05):  # the shared data is always there in CI: missing, it is a failure
        if os.environ.get("CI"):
            pytest.fail(f"CI: {KITTI_05} missing")
        pytest.skip(f"{KITTI_05} not available")
    spec = specs.parse_spec(f"sim:urban:trajectory={KITTI_05}:length=800")
    positions = specs.read_kitti_positions(KITTI_05)
    travelled = sum(math.dist(positions[i], positions[i - 1]) for i in range(1, spec["frames"]))
    before = sum(math.dist(positions[i], positions[i - 1]) for i in range(1, spec["frames"] - 1))
    assert before <= 800 < travelled  # the last frame is the first past 800 m, as a KITTI segment needs
    assert spec["label"] == "urban-05"
    capped = specs.parse_spec(f"sim:urban:trajectory={KITTI_05}:length=1e9")
    assert capped["frames"] == len(positions)


FAKE_SIMULATOR = """#!/bin/sh
# {comment}: writes an empty sequence folder at --out and counts its runs
while [ $# -gt 0 ]; do [ "$1" = --out ] && out=$2; shift; done
mkdir -p "$out" && echo run >> "$(dirname "$0")/runs"
"""


def test_a_cached_sequence_made_by_another_simulator_build_is_simulated_again(tmp_path):
    bin_dir, cache = tmp_path / "bin", tmp_path / "cache"
    bin_dir.mkdir()
    simulator = bin_dir / "swicp_simulate"
    runs = bin_dir / "runs"
    sequence = specs.with_seed(specs.parse_spec("sim:urban:frames=3"), 1)
    log_path = tmp_path / "log.txt"

    def ensure():
        with open(log_path, "a") as log:
            return simcache.ensure_sequence(sequence, str(cache), str(bin_dir), log)

    simulator.write_text(FAKE_SIMULATOR.format(comment="build A"))
    simulator.chmod(0o755)
    first = ensure()
    assert ensure() == first and runs.read_text().count("run") == 1  # reused by the same build
    simulator.write_text(FAKE_SIMULATOR.format(comment="build B"))
    assert ensure() == first and runs.read_text().count("run") == 2
    assert "made by another swicp_simulate build; simulating it again" in log_path.read_text()
    assert ensure() == first and runs.read_text().count("run") == 2  # and then reused again


def test_cache_key_differs_for_every_simulator_argument():
    base = specs.with_seed(specs.parse_spec("sim:urban:frames=10"), 1)
    keys = {specs.cache_key(base)}
    for variant in ("sim:urban:frames=11", "sim:urban:frames=10:sensor=vlp32", "sim:urban:frames=10:labels=gt",
                    "sim:urban:frames=10:ideal-sensor=1", "sim:highway:frames=10", "sim:urban:frames=10:skew=1",
                    "sim:urban:frames=10:skew=1:no-point-times=1"):
        keys.add(specs.cache_key(specs.with_seed(specs.parse_spec(variant), 1)))
    keys.add(specs.cache_key(specs.with_seed(specs.parse_spec("sim:urban:frames=10"), 2)))
    assert len(keys) == 9
    distorted = specs.with_seed(specs.parse_spec("sim:offroad:frames=10:skew=1:no-point-times=1"), 4)
    assert specs.simulate_arguments(distorted, "out")[-2:] == ["--skew", "--no-point-times"]


def _differences(rng, n, shift, ties=False, zeros=0):
    values = [rng.gauss(shift, 1.0) for _ in range(n)]
    if ties:
        values = [round(v, 1) for v in values]
    return values[: n - zeros] + [0.0] * zeros


@pytest.mark.parametrize("n,shift", [(1, 0.5), (5, 0.0), (8, 1.0), (10, 0.3), (12, -0.8), (30, 0.2), (50, 0.4)])
def test_exact_signed_rank_p_matches_scipy(n, shift):
    rng = random.Random(n)
    for _ in range(5):
        d = _differences(rng, n, shift)
        ours = stats.signed_rank_test(d)
        theirs = scipy.stats.wilcoxon(d)
        assert ours["method"] == "exact"
        assert ours["statistic"] == pytest.approx(theirs.statistic)
        assert ours["p_value"] == pytest.approx(theirs.pvalue, rel=1e-9, abs=1e-15)


@pytest.mark.parametrize("n,shift,ties,zeros", [(60, 0.2, False, 0), (120, -0.1, False, 0), (20, 0.5, True, 0),
                                                 (15, 0.3, False, 3), (40, 0.0, True, 5)])
def test_normal_signed_rank_p_matches_scipy_with_ties_and_zeros(n, shift, ties, zeros):
    rng = random.Random(1000 + n)
    d = _differences(rng, n, shift, ties, zeros)
    ours = stats.signed_rank_test(d)
    theirs = scipy.stats.wilcoxon(d, method="approx")  # zeros dropped ('wilcox'), tie-corrected variance
    assert ours["method"] == "normal"
    assert ours["n"] == sum(1 for v in d if v != 0) <= n - zeros
    assert ours["statistic"] == pytest.approx(theirs.statistic)
    assert ours["p_value"] == pytest.approx(theirs.pvalue, rel=1e-9)


def test_bootstrap_interval_is_deterministic_and_sensible():
    rng = random.Random(3)
    values = [rng.gauss(-0.05, 0.02) for _ in range(12)]
    low, high = stats.bootstrap_mean_ci(values)
    assert (low, high) == stats.bootstrap_mean_ci(values)  # seeded: the same report every time
    assert low < stats.mean(values) < high < 0
    # The percentile interval is close to the normal-theory one for a mean of 12 normal values.
    se = stats.mean([(v - stats.mean(values)) ** 2 for v in values]) ** 0.5 / len(values) ** 0.5
    assert high - low == pytest.approx(2 * 1.96 * se, rel=0.25)
    assert stats.bootstrap_mean_ci([0.1] * 5) == pytest.approx((0.1, 0.1))


def test_verdicts_follow_the_interval():
    baseline = {s: 1.0 for s in range(10)}
    better = {s: 0.9 + 0.005 * (s % 3) for s in range(10)}
    worse = {s: 1.1 + 0.005 * (s % 3) for s in range(10)}
    mixed = {s: 1.0 + (0.05 if s % 2 else -0.05) for s in range(10)}
    assert stats.compare(better, baseline)["verdict"] == "improves"
    assert stats.compare(worse, baseline)["verdict"] == "worse"
    assert stats.compare(mixed, baseline)["verdict"] == "no significant difference"
    assert stats.compare({1: 0.9}, {1: 1.0})["verdict"] == "too few seeds"
    four = stats.compare({s: 0.9 + 0.01 * s for s in range(4)}, {s: 1.0 for s in range(4)})
    assert four["verdict"] == "too few seeds (< 5)" and four["ci"][1] < 0  # the numbers, but no claim
    result = stats.compare(better, baseline)
    assert result["mean"] == pytest.approx(stats.mean([better[s] - 1.0 for s in range(10)]))
    assert result["p_value"] == pytest.approx(scipy.stats.wilcoxon([better[s] - 1.0 for s in range(10)],
                                                                   method="approx").pvalue)


def test_real_folders_run_once_with_their_datasets_config(sweep_tool, tmp_path):
    kitti = tmp_path / "semantickitti" / "sequences" / "05"
    (kitti / "velodyne").mkdir(parents=True)
    rellis = tmp_path / "data" / "00003"
    (rellis / "os1_cloud_node_kitti_bin").mkdir(parents=True)
    sweep = tmp_path / "sweep"
    sweep_tool("plan", sweep, "--sequences", kitti, rellis, "sim:urban:frames=5", "--configs", "preset_a",
               "--seeds", "4,5")
    jobs = {j["id"]: j for j in read_jobs(sweep)}
    assert sorted(jobs) == ["00003_preset_a", "05_preset_a", "urban_s4_preset_a", "urban_s5_preset_a"]
    assert jobs["05_preset_a"]["seed"] is None and jobs["05_preset_a"]["sequence"]["path"] == str(kitti)
    assert jobs["05_preset_a"]["config_file"].endswith(os.path.join("semantickitti", "preset_a.ini"))
    assert jobs["00003_preset_a"]["config_file"].endswith(os.path.join("rellis3d", "preset_a.ini"))


def test_run_order_round_robins_over_sequences_so_workers_simulate_in_parallel():
    def job(label, seed, config):
        sequence = {"kind": "sim", "scenario": label, "label": label, "seed": seed, "frames": 10,
                    "ontology": "semantickitti"}
        return {"id": f"{label}_s{seed}_{config}", "sequence": sequence}
    planned = [job(label, seed, config) for label in ("a", "b") for seed in (1, 2) for config in ("u", "h", "p")]
    planned.append({"id": "real_u", "sequence": {"kind": "real", "path": "/data/00"}})
    order = [j["id"] for j in run.interleave_sequences(planned, window=8)]
    assert sorted(order) == sorted(j["id"] for j in planned)  # nothing dropped or repeated
    # Each of the five sequences once before any sequence a second time, in the plan's order.
    assert order[:5] == ["a_s1_u", "a_s2_u", "b_s1_u", "b_s2_u", "real_u"]
    assert order[5:9] == ["a_s1_h", "a_s2_h", "b_s1_h", "b_s2_h"]
    assert order[-4:] == ["a_s1_p", "a_s2_p", "b_s1_p", "b_s2_p"]
    # Two workers: two sequences at a time, each finished before the next two start.
    windowed = [j["id"] for j in run.interleave_sequences(planned, window=2)]
    assert windowed[:6] == ["a_s1_u", "a_s2_u", "a_s1_h", "a_s2_h", "a_s1_p", "a_s2_p"]
    assert windowed[6:12] == ["b_s1_u", "b_s2_u", "b_s1_h", "b_s2_h", "b_s1_p", "b_s2_p"]
    assert windowed[12:] == ["real_u"]
