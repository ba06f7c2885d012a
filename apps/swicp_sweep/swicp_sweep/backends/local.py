"""local: a pool of N worker processes on this machine."""
import concurrent.futures
import os
import subprocess

from .. import layout, tools
from ..fileio import write_json_atomic


def run(sweep, job_ids, options):
    command = tools.self_command() + ["run-job", sweep]
    with concurrent.futures.ThreadPoolExecutor(max_workers=options.jobs) as pool:
        list(pool.map(lambda job_id: _run_one(sweep, command, job_id), job_ids))


def _run_one(sweep, command, job_id):
    result = subprocess.run(command + [job_id], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    # run-job writes failed.json itself; this covers a worker that died before it could.
    if result.returncode != 0 and not os.path.isfile(layout.failed_marker(sweep, job_id)):
        os.makedirs(layout.job_dir(sweep, job_id), exist_ok=True)
        log = layout.log_file(sweep, job_id)
        with open(log, "a") as f:
            f.write(result.stderr)
        write_json_atomic(layout.failed_marker(sweep, job_id),
                          {"error": f"worker exited with {result.returncode}", "log": log})
