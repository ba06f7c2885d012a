"""Command line: plan, run, run-job, status, report, and all (= plan + run + report; docs/sweep.md)."""
import argparse
import os

from .errors import run_tool
from . import jobrun, layout, plan, report, run


def _add_plan_options(p):
    p.add_argument("--sequences", nargs="+", required=True, metavar="SPEC",
                   help="sim:SCENARIO[:key=value...] or a sequence folder")
    p.add_argument("--configs", nargs="+", required=True, metavar="CONFIG",
                   help="NAME (configs/<dataset>/NAME.ini) or FILE.ini, optionally +section.key=value...")
    p.add_argument("--seeds", help="seeds of the simulated sequences without seed=, e.g. 21-30,101")
    p.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE", help="override for every job (repeatable)")
    p.add_argument("--bin-dir", help="folder of swicp_odometry/swicp_simulate (default: next to swicp_sweep)")
    p.add_argument("--config-dir", help="extra folder to look NAME configs up in (first)")
    p.add_argument("--cache", help="folder of simulated sequences, shareable between sweeps (default SWEEP/sequences)")
    p.add_argument("--threads", type=int, default=1, help="swicp_odometry --threads per job (default 1)")
    p.add_argument("--drop-scans", action="store_true",
                   help="delete a simulated sequence's scans once all its jobs are done (keeps poses.txt)")


def add_run_options(p):
    p.add_argument("--backend", choices=("local", "parallel", "slurm"), default="local")
    p.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1,
                   help="jobs at a time (local/parallel; slurm: array throttle %%K), default nproc")
    p.add_argument("--sshloginfile", help="parallel: hosts to run on (GNU parallel --sshloginfile)")
    p.add_argument("--partition", help="slurm: partition")
    p.add_argument("--time", help="slurm: time limit per task, e.g. 01:00:00")
    p.add_argument("--sbatch-args", help="slurm: extra sbatch arguments, one string")
    p.add_argument("--progress-interval", type=float, default=2.0, help="seconds between progress checks")


def _add_report_options(p, with_configs=True):
    p.add_argument("--out", help="report folder (default SWEEP/report)")
    p.add_argument("--train-seeds", help="choose the best config per scenario on these seeds")
    p.add_argument("--test-seeds", help="report on these (held-out) seeds only")
    if with_configs:
        p.add_argument("--configs", nargs="+", help="rows to show, in this order (uniform, hard_filter first)")
    p.add_argument("--baseline", default="uniform", help="config the statistics compare against")
    p.add_argument("--partial", action="store_true", help="report even though some jobs have no result")
    p.add_argument("--no-plots", action="store_true")


def _parser():
    parser = argparse.ArgumentParser(prog="swicp_sweep", description="multi-run swicp_odometry experiments")
    commands = parser.add_subparsers(dest="command", required=True)
    p = commands.add_parser("plan", help="write the job list: sequences x seeds x configs")
    p.add_argument("sweep", help="sweep folder (created)")
    _add_plan_options(p)
    r = commands.add_parser("run", help="run the unfinished jobs")
    r.add_argument("sweep")
    add_run_options(r)
    j = commands.add_parser("run-job", help="run one job (what the backends' workers call)")
    j.add_argument("sweep")
    j.add_argument("job", help="job id or line index in jobs.jsonl")
    s = commands.add_parser("status", help="count done/failed/pending jobs and list the failed ones")
    s.add_argument("sweep")
    t = commands.add_parser("report", help="tables and plots from the finished jobs")
    t.add_argument("sweep")
    _add_report_options(t)
    a = commands.add_parser("all", help="plan, run and report in one command (one table = one command)")
    a.add_argument("sweep")
    _add_plan_options(a)
    add_run_options(a)
    _add_report_options(a, with_configs=False)
    return parser


def command_status(args):
    sweep = os.path.abspath(args.sweep)
    jobs = layout.load_jobs(sweep)
    states = {job["id"]: layout.job_state(sweep, job) for job in jobs}
    counts = {state: list(states.values()).count(state) for state in ("done", "failed", "pending")}
    print(f"swicp_sweep: {len(jobs)} jobs: {counts['done']} done, {counts['failed']} failed, {counts['pending']} pending")
    for job_id, state in states.items():
        if state == "failed":
            print(f"  failed {job_id}: log {layout.log_file(sweep, job_id)}")
    return 0 if counts["done"] == len(jobs) else 1


def command_all(args):
    plan.command_plan(args)
    status = run.command_run(args)
    if status != 0:
        return status
    args.configs = None  # the report shows every planned config
    return report.command_report(args)


COMMANDS = {"plan": plan.command_plan, "run": run.command_run, "run-job": jobrun.command_run_job,
            "status": command_status, "report": report.command_report, "all": command_all}


def main(argv=None):
    args = _parser().parse_args(argv)
    return run_tool("swicp_sweep", COMMANDS[args.command], args, "finished jobs are kept, run again to resume")
