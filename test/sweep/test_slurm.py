"""The Slurm backend against a real one-node Slurm that this test starts on localhost."""
import os
import shutil
import tempfile

import pytest

from conftest import read_jobs
from slurm_cluster import SlurmCluster, why_not_startable


@pytest.fixture(scope="module")
def slurm():
    reason = why_not_startable()
    if reason:
        print(f"test_slurm: SKIPPED, cannot start a local Slurm: {reason}")
        pytest.skip(f"cannot start a local Slurm: {reason}")
    # A short path: munge and slurm sockets live in it.
    cluster = SlurmCluster(tempfile.mkdtemp(prefix="swicp-slurm-", dir="/tmp"))
    try:
        try:
            cluster.start()
        except Exception as error:  # noqa: BLE001 - any start failure is reported as the skip reason
            print(f"test_slurm: SKIPPED, local Slurm did not start: {error}")
            pytest.skip(f"local Slurm did not start: {error}")
        os.environ["SLURM_CONF"] = cluster.conf  # sbatch (called by swicp_sweep) reads it
        yield cluster
    finally:
        os.environ.pop("SLURM_CONF", None)
        cluster.stop()
        shutil.rmtree(cluster.folder, ignore_errors=True)


def test_slurm_array_runs_every_job_and_collects(slurm, sweep_tool, tmp_path, shared_cache):
    sweep = tmp_path / "sweep"
    sweep_tool("plan", sweep, "--sequences", "sim:urban:frames=15:sensor=vlp32", "--configs", "uniform",
               "hard_filter", "--seeds", "1,2", "--cache", shared_cache)
    jobs = read_jobs(sweep)
    result = sweep_tool("run", sweep, "--backend", "slurm", "-j", "2", "--progress-interval", "0.5",
                        "--time", "00:10:00")
    assert "all 4 jobs done" in result.stdout, result.stderr
    script = (sweep / "slurm" / "array.sh").read_text()
    assert "#SBATCH --time=00:10:00" in script and "SLURM_ARRAY_TASK_ID" in script
    assert sorted(os.listdir(sweep / "slurm")) == sorted(
        ["array.sh", "pending.txt"] + [f"task_{i}.log" for i in range(4)])
    for job in jobs:
        assert (sweep / "jobs" / job["id"] / "out" / "poses.txt").is_file()
    assert "4 done already, 0 to run" in sweep_tool("run", sweep, "--backend", "slurm").stdout


def test_slurm_failure_is_listed(slurm, sweep_tool, tmp_path, shared_cache):
    sweep = tmp_path / "sweep"
    sweep_tool("plan", sweep, "--sequences", "sim:urban:frames=15:sensor=vlp32", "--configs", "uniform",
               "uniform+odometry.no_such_key=1", "--seeds", "1", "--cache", shared_cache)
    result = sweep_tool("run", sweep, "--backend", "slurm", check=False)
    assert result.returncode == 1
    assert "1 of 2 jobs failed" in result.stderr and "log.txt" in result.stderr
