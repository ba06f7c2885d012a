"""The GNU parallel backend end to end (parallel is a Debian package the project installs)."""
import shutil

import pytest

from conftest import read_jobs


@pytest.mark.skipif(shutil.which("parallel") is None, reason="GNU parallel not installed (apt-get install parallel)")
def test_parallel_backend_runs_and_resumes(sweep_tool, tmp_path, shared_cache):
    sweep = tmp_path / "sweep"
    sweep_tool("plan", sweep, "--sequences", "sim:urban:frames=15:sensor=vlp32", "--configs", "uniform",
               "preset_c", "--seeds", "1,2", "--cache", shared_cache)
    jobs = read_jobs(sweep)
    result = sweep_tool("run", sweep, "--backend", "parallel", "-j", "2", "--progress-interval", "0.2")
    assert "all 4 jobs done" in result.stdout
    joblog = (sweep / "parallel" / "joblog.tsv").read_text().splitlines()
    assert len(joblog) == 1 + 4 and all(line.split("\t")[6] == "0" for line in joblog[1:])  # Exitval column
    for job in jobs:
        assert (sweep / "jobs" / job["id"] / "out" / "poses.txt").is_file()
    again = sweep_tool("run", sweep, "--backend", "parallel")
    assert "4 done already, 0 to run" in again.stdout


@pytest.mark.skipif(shutil.which("parallel") is None, reason="GNU parallel not installed (apt-get install parallel)")
def test_parallel_backend_reports_a_failure(sweep_tool, tmp_path, shared_cache):
    sweep = tmp_path / "sweep"
    sweep_tool("plan", sweep, "--sequences", "sim:urban:frames=15:sensor=vlp32", "--configs",
               "uniform+odometry.no_such_key=1", "--seeds", "1", "--cache", shared_cache)
    result = sweep_tool("run", sweep, "--backend", "parallel", check=False)
    assert result.returncode == 1 and "FAILED" in result.stderr and "log.txt" in result.stderr
