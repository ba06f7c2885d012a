"""slurm: one `sbatch --array` task per job, submitted with --wait; the markers are collected after."""
import os
import shlex
import shutil
import subprocess

from .. import tools
from ..errors import SweepError
from ..fileio import write_text_atomic


def array_script(sweep, ids_file, options):
    worker = " ".join(shlex.quote(word) for word in tools.self_command() + ["run-job", sweep])
    lines = ["#!/bin/sh", "#SBATCH --job-name=swicp_sweep",
             f"#SBATCH --output={os.path.join(sweep, 'slurm', 'task_%a.log')}"]
    if options.partition:
        lines.append(f"#SBATCH --partition={options.partition}")
    if options.time:
        lines.append(f"#SBATCH --time={options.time}")
    lines += ["# Array task i runs the job id on line i+1 of the pending list.",
              f'job_id="$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" {shlex.quote(ids_file)})"',
              f'exec {worker} "$job_id"', ""]
    return "\n".join(lines)


def run(sweep, job_ids, options):
    if shutil.which("sbatch") is None:
        raise SweepError("sbatch not found on PATH (Debian package 'slurm-wlm')")
    folder = os.path.join(sweep, "slurm")
    ids_file = os.path.join(folder, "pending.txt")
    write_text_atomic(ids_file, "".join(i + "\n" for i in job_ids))
    script = os.path.join(folder, "array.sh")
    write_text_atomic(script, array_script(sweep, ids_file, options))
    limit = f"%{options.jobs}" if options.jobs else ""
    command = ["sbatch", "--wait", "--parsable", f"--array=0-{len(job_ids) - 1}{limit}"]
    command += shlex.split(options.sbatch_args or "") + [script]
    result = subprocess.run(command, capture_output=True, text=True)
    # With --wait, sbatch exits non-zero when any task failed; that is read from the markers.
    # No job id on stdout means the submission itself failed.
    if not result.stdout.strip():
        raise SweepError(f"{script}: sbatch failed: {result.stderr.strip() or 'exit ' + str(result.returncode)}",
                         exit_code=1)
