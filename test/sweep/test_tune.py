"""swicp_tune: the compass search on a known objective, the INI rewriting, and a tiny tuning end to end."""
import csv
import math
import os
import pathlib
import subprocess

import pytest

from swicp_sweep.errors import SweepError
from swicp_sweep.search import compass_search, neighbours
from swicp_sweep.tune import base_weights, with_weights

CONFIGS = pathlib.Path(__file__).resolve().parents[2] / "configs"


def test_search_finds_the_minimum_of_a_known_objective_in_batches():
    target = {"a": 0.5, "b": 2.0, "c": 1.0}
    batches = []

    def evaluate(candidates):
        batches.append(len(candidates))
        return [sum(math.log(w[k] / target[k]) ** 2 for k in target) for w in candidates]

    best, value, trace = compass_search({"a": 1.0, "b": 1.0, "c": 1.0}, evaluate, step=2.0, min_step=1.1)
    for key in target:  # within the last step that was tried
        assert abs(math.log(best[key] / target[key])) < math.log(1.1), (key, best)
    assert value < 0.01
    assert batches[0] == 1 and all(n == 6 for n in batches[1:])  # the start, then 2 moves per weight
    assert sum(row["accepted"] for row in trace) == 1 + sum(1 for r in trace if r["round"] > 0 and r["accepted"])
    assert trace[0]["objective"] == pytest.approx(2 * math.log(2) ** 2)


def test_moves_stay_inside_the_bounds_and_a_search_that_cannot_improve_stops():
    moves = neighbours({"a": 0.03, "b": 3.0}, 2.0, 0.02, 4.0)
    assert {m["a"] for m in moves} >= {0.02, 0.06} and {m["b"] for m in moves} >= {4.0, 1.5}
    calls = []
    best, value, trace = compass_search({"a": 1.0}, lambda ws: calls.append(ws) or [1.0] * len(ws),
                                        step=2.0, min_step=1.2)
    assert best == {"a": 1.0} and value == 1.0
    assert [row["step"] for row in trace[1:]][::2] == pytest.approx([2.0, 2 ** 0.5])  # 2 ** 0.25 < 1.2: stop


def test_weights_are_read_from_and_written_into_the_class_weight_section(tmp_path):
    text = (CONFIGS / "semantickitti" / "preset_a.ini").read_text()
    weights = base_weights("preset_a.ini", text, ["category.vehicle", "class.car"])
    assert weights["category.vehicle"] > 0 and "class.car" in weights
    rewritten = with_weights(text, {"category.vehicle": 0.123, "class.car": 0.456})
    assert "category.vehicle = 0.123" in rewritten and "class.car = 0.456" in rewritten
    assert rewritten.count("category.vehicle") == text.count("category.vehicle")  # replaced, not added
    assert base_weights("x.ini", rewritten, ["category.vehicle", "class.car"]) == {"category.vehicle": 0.123,
                                                                                  "class.car": 0.456}
    with pytest.raises(SweepError, match="uniform.ini: no class_weight stage"):
        base_weights("uniform.ini", (CONFIGS / "semantickitti" / "uniform.ini").read_text(), ["category.road"])


def test_tune_end_to_end_writes_the_ini_and_its_trace_and_resumes(bin_dir, tmp_path, shared_cache):
    out = tmp_path / "tuned.ini"
    command = [os.path.join(bin_dir, "swicp_tune"), "--sequences", "sim:urban:frames=15:sensor=vlp32",
               "--seeds", "1,2", "--base", "preset_a", "--out", str(out), "--keys", "category.vehicle",
               "--objective", "ate", "--max-rounds", "1", "--cache", shared_cache, "-j", "2",
               "--progress-interval", "0.2"]
    first = subprocess.run(command, capture_output=True, text=True, timeout=240)
    assert first.returncode == 0, first.stdout + first.stderr
    assert "round 1: step x2, 2 moves" in first.stdout
    tuned = out.read_text()
    assert tuned.startswith("# Tuned by swicp_tune") and "over 2 training runs" in tuned
    with open(str(out) + ".trace.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["round"] for r in rows] == ["0", "1", "1"] and float(rows[0]["objective"]) == pytest.approx(1.0)
    chosen = [r for r in rows if r["accepted"] == "1"][-1]
    assert f"category.vehicle = {float(chosen['category.vehicle']):g}" in tuned

    second = subprocess.run(command, capture_output=True, text=True, timeout=240)
    assert second.returncode == 0, second.stderr
    assert "0 to run" in second.stdout and out.read_text() == tuned  # every run reused, the same answer


def test_tune_refuses_a_base_without_class_weights(bin_dir, tmp_path):
    result = subprocess.run([os.path.join(bin_dir, "swicp_tune"), "--sequences", "sim:urban:frames=15", "--seeds",
                             "1", "--base", "uniform", "--out", str(tmp_path / "t.ini")],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert "uniform.ini: no class_weight stage to tune" in result.stderr and "Traceback" not in result.stderr
