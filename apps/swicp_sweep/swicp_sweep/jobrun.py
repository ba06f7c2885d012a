"""`run-job`: one job, start to done marker. This is what every backend's worker executes."""
import os
import shutil
import subprocess
import time

from . import layout, simcache, tools
from .errors import SweepError, EXIT_FAILED_JOBS
from .fileio import write_json_atomic


def find_job(jobs, key):
    """A job by id, or by its line index (what a Slurm array task knows)."""
    for job in jobs:
        if job["id"] == key:
            return job
    if key.isdigit() and int(key) < len(jobs):
        return jobs[int(key)]
    raise SweepError(f"no job '{key}' in the job list ({len(jobs)} jobs)")


def odometry_command(plan, job, sequence_dir, out):
    command = [tools.executable(plan["bin_dir"], "swicp_odometry"), "--sequence", sequence_dir,
               "--config", job["config_file"], "--output", out, "--threads", str(plan.get("threads", 1)), "--quiet"]
    for assignment in job["overrides"]:
        command += ["--set", assignment]
    return command


def run_job(sweep, job, jobs):
    """Runs the job (one of the plan's `jobs`) unless it is done; returns 0 on success. Failures leave the
    log and failed.json."""
    if layout.job_state(sweep, job) == "done":
        return 0
    plan = layout.load_plan(sweep)
    folder = layout.job_dir(sweep, job["id"])
    os.makedirs(folder, exist_ok=True)
    for marker in (layout.failed_marker(sweep, job["id"]), layout.done_marker(sweep, job["id"])):
        if os.path.exists(marker):
            os.unlink(marker)
    started = time.time()
    log_path = layout.log_file(sweep, job["id"])
    with open(log_path, "w") as log:
        try:
            _run_steps(sweep, plan, job, log)
        except (SweepError, OSError) as error:
            log.write(f"swicp_sweep: job {job['id']} failed: {error}\n")
            write_json_atomic(layout.failed_marker(sweep, job["id"]),
                              {"error": str(error), "log": log_path, "seconds": time.time() - started})
            return EXIT_FAILED_JOBS
    write_json_atomic(layout.done_marker(sweep, job["id"]),
                      {"fingerprint": layout.job_fingerprint(job), "seconds": time.time() - started})
    simcache.drop_scans_when_unused(sweep, plan, job, jobs, lambda other: layout.job_state(sweep, other) == "done")
    return 0


def _run_steps(sweep, plan, job, log):
    sequence_dir = simcache.ensure_sequence(job["sequence"], plan["cache_dir"], plan["bin_dir"], log)
    final = layout.output_dir(sweep, job["id"])
    tmp = final + ".tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    command = odometry_command(plan, job, sequence_dir, tmp)
    log.write("swicp_sweep: running: " + " ".join(command) + "\n")
    log.flush()
    result = subprocess.run(command, stdout=log, stderr=subprocess.STDOUT)
    if result.returncode != 0:
        raise SweepError(f"swicp_odometry exited with {result.returncode}")
    if not os.path.isfile(os.path.join(tmp, "poses.txt")):
        raise SweepError(f"{tmp}: swicp_odometry wrote no poses.txt")
    shutil.rmtree(final, ignore_errors=True)
    os.rename(tmp, final)


def command_run_job(args):
    sweep = os.path.abspath(args.sweep)
    jobs = layout.load_jobs(sweep)
    return run_job(sweep, find_job(jobs, args.job), jobs)
