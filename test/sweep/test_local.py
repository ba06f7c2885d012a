"""The local backend end to end on tiny simulated sequences: outputs, resume, and a failing job."""
import json
import os
import pathlib

from conftest import read_jobs

CONFIGS = pathlib.Path(__file__).resolve().parents[2] / "configs"

TINY = "sim:urban:frames=15:sensor=vlp32"


def _plan(sweep_tool, sweep, cache, *configs, seeds="1,2"):
    sweep_tool("plan", sweep, "--sequences", TINY, "--configs", *configs, "--seeds", seeds, "--cache", cache)
    return read_jobs(sweep)


def test_local_runs_every_job_once_and_resumes(sweep_tool, tmp_path, shared_cache):
    sweep = tmp_path / "sweep"
    jobs = _plan(sweep_tool, sweep, shared_cache, "uniform", "hard_filter")
    assert len(jobs) == 4
    first = sweep_tool("run", sweep, "--backend", "local", "-j", "2", "--progress-interval", "0.2")
    assert "4 to run" in first.stdout and "all 4 jobs done" in first.stdout
    assert "4/4 done, 0 failed" in first.stderr  # the final progress line
    for job in jobs:
        out = sweep / "jobs" / job["id"] / "out"
        assert len((out / "poses.txt").read_text().splitlines()) == 15
        assert (out / "frames.csv").read_text().startswith("frame,")
        assert json.loads((out / "metrics.json").read_text())["pose_count"] == 15
    # One simulated sequence per seed, shared by both configs.
    simulated = [d for d in os.listdir(shared_cache) if d.startswith("urban_s") and not d.endswith(".lock")]
    assert sorted(d.split("_")[1] for d in simulated if "_f15_" in d) == ["s1", "s2"]
    markers = {j["id"]: os.stat(sweep / "jobs" / j["id"] / "done.json").st_mtime_ns for j in jobs}

    second = sweep_tool("run", sweep)
    assert "4 done already, 0 to run" in second.stdout
    assert markers == {j["id"]: os.stat(sweep / "jobs" / j["id"] / "done.json").st_mtime_ns for j in jobs}
    status = sweep_tool("status", sweep)
    assert "4 done, 0 failed, 0 pending" in status.stdout

    # Planning one more config keeps the finished jobs: only the new ones run.
    _plan(sweep_tool, sweep, shared_cache, "uniform", "hard_filter", "preset_a")
    third = sweep_tool("run", sweep, "-j", "2")
    assert "4 done already, 2 to run" in third.stdout


def test_a_failing_job_is_reported_with_its_log_and_retried(sweep_tool, tmp_path, shared_cache):
    broken = tmp_path / "broken.ini"
    broken.write_text("[odometry]\nmax_iterations = many\n")
    sweep = tmp_path / "sweep"
    jobs = _plan(sweep_tool, sweep, shared_cache, "uniform", str(broken), seeds="1")
    failing = next(j for j in jobs if j["config"] == "broken")

    result = sweep_tool("run", sweep, "-j", "2", check=False)
    assert result.returncode == 1
    log = sweep / "jobs" / failing["id"] / "log.txt"
    assert f"FAILED {failing['id']}: swicp_odometry exited with" in result.stderr
    assert str(log) in result.stderr
    assert "1 of 2 jobs failed" in result.stderr
    assert "max_iterations" in log.read_text()  # swicp_odometry's own message is kept in the log
    assert "1 failed" in sweep_tool("status", sweep, check=False).stdout

    again = sweep_tool("run", sweep, check=False)
    assert again.returncode == 1 and "1 done already, 1 to run" in again.stdout

    refused = sweep_tool("report", sweep, check=False)
    assert refused.returncode == 1
    assert f"missing result {failing['id']}" in refused.stderr and "--partial" in refused.stderr


def test_report_reads_real_outputs_of_short_runs(sweep_tool, tmp_path, shared_cache):
    """15 frames have no 100 m KITTI segment: the tables say n/a, the per-frame plots are still drawn."""
    sweep = tmp_path / "sweep"
    _plan(sweep_tool, sweep, shared_cache, "uniform", "preset_c", seeds="1")
    sweep_tool("run", sweep, "-j", "2")
    text = sweep_tool("report", sweep).stdout
    assert "| uniform | n/a | n/a |" in text
    plots = sorted(os.listdir(sweep / "report" / "plots"))
    assert plots == ["urban_runtime.svg", "urban_trajectory.svg", "urban_weight_mass.svg"]
    weight_plot = (sweep / "report" / "plots" / "urban_weight_mass.svg").read_text()
    assert "structure" in weight_plot and "road" in weight_plot
    csv_rows = (sweep / "report" / "runs.csv").read_text().splitlines()
    assert len(csv_rows) == 3 and csv_rows[1].split(",")[:3] == ["urban", "1", "uniform"]


def test_editing_a_config_reruns_its_jobs_only(sweep_tool, tmp_path, shared_cache):
    mine = tmp_path / "mine.ini"
    mine.write_text((CONFIGS / "semantickitti" / "uniform.ini").read_text())
    sweep = tmp_path / "sweep"
    _plan(sweep_tool, sweep, shared_cache, "uniform", str(mine), seeds="1")
    sweep_tool("run", sweep, "-j", "2")
    mine.write_text(mine.read_text() + "\n# edited: the job must run again\n")
    _plan(sweep_tool, sweep, shared_cache, "uniform", str(mine), seeds="1")
    assert "1 done already, 1 to run" in sweep_tool("run", sweep, "-j", "2").stdout


def test_drop_scans_deletes_a_sequence_once_all_its_jobs_are_done(sweep_tool, tmp_path):
    cache = tmp_path / "cache"
    sweep = tmp_path / "sweep"
    sweep_tool("plan", sweep, "--sequences", TINY, "--configs", "uniform", "hard_filter", "--seeds", "3",
               "--cache", cache, "--drop-scans")
    jobs = read_jobs(sweep)
    assert not cache.exists() or not any(d.is_dir() for d in cache.iterdir())  # planning simulates nothing

    sweep_tool("run-job", sweep, jobs[0]["id"])
    (folder,) = [d for d in cache.iterdir() if d.is_dir()]
    assert (folder / "velodyne").is_dir(), "the second config still needs the scans"

    sweep_tool("run-job", sweep, jobs[1]["id"])
    assert not (folder / "velodyne").exists() and not (folder / "labels").exists()
    assert not (folder / ".complete").exists() and (folder / ".scans_dropped").is_file()
    assert len((folder / "poses.txt").read_text().splitlines()) == 15  # the report's ground truth stays
    report = sweep_tool("report", sweep, "--no-plots")
    assert report.returncode == 0

    # A job that needs the scans again (here: re-planned with another setting) simulates them again.
    sweep_tool("plan", sweep, "--sequences", TINY, "--configs", "uniform", "--seeds", "3", "--cache", cache,
               "--set", "registration.max_iterations=20")
    sweep_tool("run", sweep, "-j", "1")
    assert (folder / "velodyne").is_dir() and (folder / ".complete").is_file()
