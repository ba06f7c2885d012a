"""`run`: the pending (and previously failed) jobs on a backend, then the failures with their logs."""
import os
import sys

from . import layout, specs
from .backends import BACKENDS
from .errors import EXIT_FAILED_JOBS
from .fileio import read_json
from .progress import Progress


def command_run(args):
    sweep = os.path.abspath(args.sweep)
    layout.load_plan(sweep)
    jobs = layout.load_jobs(sweep)
    todo = interleave_sequences([job for job in jobs if layout.job_state(sweep, job) != "done"], args.jobs)
    print(f"swicp_sweep: {len(jobs)} jobs, {len(jobs) - len(todo)} done already, {len(todo)} to run "
          f"({args.backend} backend)", flush=True)
    if todo:
        with Progress(sweep, jobs, interval=args.progress_interval):
            BACKENDS[args.backend](sweep, [job["id"] for job in todo], args)
    return report_outcome(sweep, jobs, args.backend, [job["id"] for job in todo])


def interleave_sequences(jobs, window):
    """The jobs round-robin over their sequences, `window` sequences at a time, keeping the plan's order
    otherwise.

    The plan lists a sequence's configs one after another, so N workers taking jobs in that order all
    wanted the same not-yet-simulated sequence, and N - 1 of them waited on its lock: simulation, the
    slower half of a sweep, ran on one core. Interleaved, the first N jobs need N different sequences.
    Windows of N sequences (N = the jobs run at a time) finish a sequence's jobs soon after it is made,
    so with --drop-scans only about 2N sequences are on disk at any time, not all of them.
    """
    first_seen = {}
    seen = {}
    ranked = []
    for position, job in enumerate(jobs):
        sequence = job["sequence"]
        key = sequence["path"] if sequence["kind"] == "real" else specs.cache_key(sequence)
        first_seen.setdefault(key, len(first_seen))
        ranked.append((first_seen[key] // max(1, window), seen.get(key, 0), position, job))
        seen[key] = seen.get(key, 0) + 1
    return [job for *_, job in sorted(ranked, key=lambda r: r[:3])]


def report_outcome(sweep, jobs, backend, submitted):
    """Lists every job that did not finish, with its log; non-zero exit when there is one."""
    unfinished = [job for job in jobs if layout.job_state(sweep, job) != "done"]
    for job in unfinished:
        print(f"swicp_sweep: FAILED {job['id']}: {_reason(sweep, job, backend, submitted)}", file=sys.stderr)
    if unfinished:
        print(f"swicp_sweep: {len(unfinished)} of {len(jobs)} jobs failed; fix and run again "
              f"(finished jobs are kept)", file=sys.stderr)
        return EXIT_FAILED_JOBS
    print(f"swicp_sweep: all {len(jobs)} jobs done")
    return 0


def _reason(sweep, job, backend, submitted):
    marker = layout.failed_marker(sweep, job["id"])
    if os.path.isfile(marker):
        failure = read_json(marker)
        return f"{failure.get('error', 'failed')}; log {failure.get('log', layout.log_file(sweep, job['id']))}"
    if backend == "slurm" and job["id"] in submitted:
        task = submitted.index(job["id"])
        return f"no result (task killed?); Slurm log {os.path.join(sweep, 'slurm', f'task_{task}.log')}"
    return f"no result; log {layout.log_file(sweep, job['id'])}"
