"""Where everything of one sweep lives, so that every module agrees on the paths.

SWEEP/plan.json            settings of the plan (bin folder, cache folder, the arguments)
SWEEP/jobs.jsonl           one job a line; line i is Slurm array task i
SWEEP/jobs/ID/out/         the job's swicp_odometry outputs (poses.txt, frames.csv, metrics.json)
SWEEP/jobs/ID/log.txt      everything the job printed
SWEEP/jobs/ID/done.json    written last (atomically): the job finished
SWEEP/jobs/ID/failed.json  the job failed (exit code, log path); removed when it is retried
CACHE/KEY/                 one simulated sequence, shared by all configs (default SWEEP/sequences)
"""
import hashlib
import json
import os

from .errors import SweepError
from .fileio import read_json


def plan_file(sweep):
    return os.path.join(sweep, "plan.json")


def jobs_file(sweep):
    return os.path.join(sweep, "jobs.jsonl")


def job_dir(sweep, job_id):
    return os.path.join(sweep, "jobs", job_id)


def output_dir(sweep, job_id):
    return os.path.join(job_dir(sweep, job_id), "out")


def log_file(sweep, job_id):
    return os.path.join(job_dir(sweep, job_id), "log.txt")


def done_marker(sweep, job_id):
    return os.path.join(job_dir(sweep, job_id), "done.json")


def failed_marker(sweep, job_id):
    return os.path.join(job_dir(sweep, job_id), "failed.json")


def job_fingerprint(job):
    """Changes when anything that affects the job's result changes (then a done job runs again)."""
    return hashlib.sha1(json.dumps(job, sort_keys=True).encode()).hexdigest()


def load_plan(sweep):
    path = plan_file(sweep)
    if not os.path.isfile(path):
        raise SweepError(f"{path}: no plan in this sweep folder (run 'swicp_sweep plan' first)")
    return read_json(path)


def load_jobs(sweep):
    path = jobs_file(sweep)
    if not os.path.isfile(path):
        raise SweepError(f"{path}: no job list (run 'swicp_sweep plan' first)")
    jobs = []
    with open(path) as f:
        for number, line in enumerate(f, start=1):
            if line.strip():
                try:
                    jobs.append(json.loads(line))
                except json.JSONDecodeError as e:
                    raise SweepError(f"{path}:{number}: not a JSON job ({e.msg})") from None
    return jobs


def job_state(sweep, job):
    """'done', 'failed' or 'pending'; a done marker of an older version of the job counts as pending."""
    done = done_marker(sweep, job["id"])
    if os.path.isfile(done) and read_json(done).get("fingerprint") == job_fingerprint(job):
        return "done"
    if os.path.isfile(failed_marker(sweep, job["id"])):
        return "failed"
    return "pending"
