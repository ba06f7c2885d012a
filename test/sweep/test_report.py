"""report: paper tables (best in bold), statistics verdicts, training/held-out selection, plots; and
the segment-weighted pooling checked against swicp_eval's own pooled numbers."""
import json
import math
import os
import re
import subprocess
import xml.etree.ElementTree as ElementTree

import pytest

from conftest import read_jobs
from fake_sweep import pose_line, write_job_output
from swicp_sweep import collect, layout

TRAIN, TEST = range(1, 5), range(5, 17)


def factor(config, scenario, seed):
    """How each config's drift relates to uniform's, by design of the test."""
    wiggle = 0.004 * ((seed * 7) % 5 - 2)
    if config == "preset_a":
        return 0.9 + wiggle                              # clearly better on every seed
    if config == "hard_filter":
        return 1.0 + (0.03 if seed % 2 else -0.03)       # no consistent difference
    if config == "preset_b":
        return 0.8 if seed in TRAIN and scenario == "urban" else 1.1 + wiggle  # best on training only
    return 1.0


@pytest.fixture
def fake_sweep(sweep_tool, tmp_path):
    sweep = tmp_path / "sweep"
    sweep_tool("plan", sweep, "--sequences", "sim:urban:frames=20", "sim:offroad:frames=20", "--configs",
               "uniform", "hard_filter", "preset_a", "preset_b", "--seeds", "1-16")
    plan = layout.load_plan(str(sweep))
    values = {}
    for job in read_jobs(sweep):
        base = (0.5 if job["scenario"] == "urban" else 0.1) * (1 + 0.1 * (job["seed"] % 4))
        t_err = base * factor(job["config"], job["scenario"], job["seed"])
        segments = 40 + 8 * job["seed"]
        write_job_output(str(sweep), plan, job, t_err, 0.3 * t_err, segments)
        values[job["id"]] = (job, segments)
    return sweep, values


def _table_rows(markdown, heading):
    section = markdown.split(heading, 1)[1].split("\n## ", 1)[0]
    return [line.split("|")[1:-1] for line in section.splitlines() if line.startswith("| ")][1:]


def test_report_tables_bold_the_best_and_pool_segments(fake_sweep, sweep_tool):
    sweep, values = fake_sweep
    result = sweep_tool("report", sweep, "--train-seeds", "1-4", "--test-seeds", "5-16")
    text = (sweep / "report" / "report.md").read_text()
    assert text == result.stdout
    rows = _table_rows(text, "## Drift")
    assert [r[0].strip() for r in rows] == ["uniform", "hard_filter", "preset_a", "preset_b"]
    # preset_a is best everywhere on the held-out seeds: its two numbers are bold in every column.
    preset_a = rows[2]
    assert all(re.fullmatch(r" \*\*[\d.]+\*\* / \*\*[\d.]+\*\* ", cell) for cell in preset_a[1:]), preset_a
    assert all("**" not in cell for cell in rows[3][1:])
    # The average column pools every segment of the held-out runs (segment-weighted, as KITTI).
    mine = [(job, segments) for job, segments in values.values()
            if job["config"] == "preset_a" and job["seed"] in TEST]
    runs = [json.load(open(os.path.join(layout.output_dir(str(sweep), job["id"]), "metrics.json")))["kitti"]
            for job, _ in mine]
    expected = sum(k["translation_percent"] * k["segment_count"] for k in runs) / sum(k["segment_count"] for k in runs)
    assert preset_a[3].split("/")[1].strip() == f"**{expected:.3f}**"
    assert f"{sum(k['translation_percent'] for k in runs) / len(runs):.3f}" != f"{expected:.3f}"  # not a plain mean


def test_report_statistics_and_training_selection(fake_sweep, sweep_tool):
    sweep, _ = fake_sweep
    text = sweep_tool("report", sweep, "--train-seeds", "1-4", "--test-seeds", "5-16").stdout
    selection = {r[0].strip(): r[1].strip() for r in _table_rows(text, "## Chosen on the training seeds")}
    assert selection == {"urban": "preset_b", "offroad": "preset_a"}  # chosen on training seeds, not test
    verdicts = {(r[0].strip(), r[1].strip()): (r[2].strip(), r[6].strip()) for r in _table_rows(text, "## Against")}
    assert verdicts[("urban", "preset_a")] == ("12", "improves")
    assert verdicts[("offroad", "hard_filter")] == ("12", "no significant difference")
    assert verdicts[("urban", "preset_b")] == ("12", "worse")  # held-out seeds overturn the training choice


def test_report_writes_plots_and_csv(fake_sweep, sweep_tool):
    sweep, _ = fake_sweep
    text = sweep_tool("report", sweep, "--test-seeds", "5-16").stdout
    links = re.findall(r"\]\((plots/[^)]+\.svg)\)", text)
    kinds = {os.path.basename(link).split("_", 1)[1] for link in links}
    assert kinds == {"trajectory.svg", "drift_translation.svg", "drift_rotation.svg", "weight_mass.svg",
                     "runtime.svg"}
    assert len(links) == 10
    for link in links:
        root = ElementTree.parse(sweep / "report" / link).getroot()
        assert root.tag.endswith("svg") and root.findall(".//{http://www.w3.org/2000/svg}polyline")
    trajectory = (sweep / "report" / "plots" / "urban_trajectory.svg").read_text()
    assert "ground truth" in trajectory and "uniform" in trajectory and "preset_a" in trajectory
    lines = (sweep / "report" / "runs.csv").read_text().splitlines()
    assert len(lines) == 1 + 2 * 4 * 12


def test_report_lists_missing_jobs(fake_sweep, sweep_tool):
    sweep, values = fake_sweep
    job = next(job for job, _ in values.values() if job["seed"] == 7 and job["config"] == "preset_a")
    os.unlink(layout.done_marker(str(sweep), job["id"]))
    refused = sweep_tool("report", sweep, check=False)
    assert refused.returncode == 1 and f"missing result {job['id']}" in refused.stderr
    partial = sweep_tool("report", sweep, "--partial", "--no-plots").stdout
    assert "**Missing results**" in partial and job["id"] in partial


def _write_trajectory(path, count, drift):
    """A drive of 1 m steps along a gentle curve; `drift` bends the estimate a little more each step."""
    with open(path, "w") as f:
        x = z = yaw = 0.0
        for i in range(count):
            f.write(pose_line(x, z, yaw))
            yaw += 0.002 * math.sin(i / 50.0) + drift
            x, z = x + math.sin(yaw), z + math.cos(yaw)


def test_pooling_matches_swicp_eval(bin_dir, tmp_path):
    pairs = []
    for name, count, drift in (("a", 700, 1e-4), ("b", 420, -2e-4), ("c", 1100, 5e-5)):
        gt, est = tmp_path / f"{name}_gt.txt", tmp_path / f"{name}_est.txt"
        _write_trajectory(gt, count, 0.0)
        _write_trajectory(est, count, drift)
        pairs.append((gt, est))
    records = []
    for gt, est in pairs:
        json_file = tmp_path / (gt.name + ".json")
        subprocess.run([os.path.join(bin_dir, "swicp_eval"), "--gt", gt, "--est", est, "--json", json_file],
                       check=True, capture_output=True)
        records.append(collect.metrics_record(json.load(open(json_file))))
    pooled_file = tmp_path / "pooled.json"
    arguments = [a for gt, est in pairs for a in ("--gt", gt, "--est", est)]
    subprocess.run([os.path.join(bin_dir, "swicp_eval")] + arguments + ["--json", pooled_file], check=True,
                   capture_output=True)
    pooled = json.load(open(pooled_file))["pooled"]
    ours = collect.pooled_kitti(records)
    assert ours["segments"] == pooled["segment_count"]
    assert ours["t_err"] == pytest.approx(pooled["translation_percent"], rel=1e-9)
    assert ours["r_err"] == pytest.approx(pooled["rotation_deg_per_100m"], rel=1e-9)
    per_length = {row["length_m"]: row for row in pooled["per_length"] if row["segment_count"]}
    rows = collect.pooled_per_length(records)
    assert [r[0] for r in rows] == sorted(per_length)
    for length, t_err, r_err in rows:
        assert t_err == pytest.approx(per_length[length]["translation_percent"], rel=1e-9)
        assert r_err == pytest.approx(per_length[length]["rotation_deg_per_100m"], rel=1e-9)


def test_state_columns_of_frames_csv_get_their_own_plot(tmp_path):
    from swicp_sweep import plots
    frames = [{"frame": str(i), "weight_road": "1", "adaptive.lambda_vegetation": str(1.0 - 0.1 * i),
               "adaptive.lambda_road": "" if i == 0 else "1.2"} for i in range(5)]
    assert plots.state_columns(frames) == ["adaptive.lambda_vegetation", "adaptive.lambda_road"]
    path = tmp_path / "state.svg"
    plots.state_plot(str(path), "state", frames)
    root = ElementTree.parse(path).getroot()
    assert len(root.findall(".//{http://www.w3.org/2000/svg}polyline")) == 2
    assert "adaptive.lambda_vegetation" in path.read_text()
    assert plots.state_columns([{"frame": "0", "weight_road": "1"}]) == []


def test_every_config_that_reports_state_gets_a_state_plot(fake_sweep, sweep_tool):
    # hard_filter is neither the baseline nor the best, whose plots the report shows; its reported state
    # (an adaptive stage's lambda, say) is plotted all the same.
    sweep, values = fake_sweep
    for job, _ in values.values():
        if job["config"] != "hard_filter":
            continue
        frames = os.path.join(layout.output_dir(str(sweep), job["id"]), "frames.csv")
        lines = open(frames).read().splitlines()
        rows = [lines[0] + ",adaptive.lambda_road"] + [line + f",{1.0 + 0.01 * i}" for i, line in enumerate(lines[1:])]
        with open(frames, "w") as f:
            f.write("\n".join(rows) + "\n")
    sweep_tool("report", sweep, "--train-seeds", "1-4", "--test-seeds", "5-16")
    plots_dir = sweep / "report" / "plots"
    for scenario in ("urban", "offroad"):
        assert (plots_dir / f"{scenario}_state_hard_filter.svg").is_file()
        assert not (plots_dir / f"{scenario}_state_preset_a.svg").exists()  # the best reports no state
    assert "state over time (hard_filter)" in (sweep / "report" / "report.md").read_text()
