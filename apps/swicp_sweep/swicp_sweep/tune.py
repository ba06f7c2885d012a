"""swicp_tune: class weights that minimise the drift on training sequences (docs/sweep.md, "Tuning").

Every evaluation is a swicp_sweep job (one candidate config x the training sequences x seeds) in one
sweep folder beside the output, so the backends (local, GNU parallel, Slurm), the progress line,
resuming and the failure reports are the sweep's own.
"""
import argparse
import csv
import hashlib
import json
import os
import re

from . import collect, configs as configs_mod, plan, run, specs, tools
from .cli import add_run_options
from .errors import SweepError, EXIT_FAILED_JOBS, run_tool
from .fileio import write_text_atomic
from .search import compass_search

SECTION = "stage.class_weight"
CATEGORIES = ("structure", "road", "ground", "vegetation", "vehicle", "dynamic", "void")
_HEADER = re.compile(r"^\s*\[([^\]]+)\]\s*$")
_ASSIGNMENT = re.compile(r"^\s*([^=#;\s][^=]*?)\s*=\s*(.*?)\s*$")


def _sections(lines):
    """Yields (section, key, value, line index) for every key = value line (comments and blanks skipped)."""
    section = None
    for index, line in enumerate(lines):
        text = line.split("#", 1)[0].split(";", 1)[0]
        header = _HEADER.match(text)
        if header:
            section = header.group(1).strip()
            continue
        assignment = _ASSIGNMENT.match(text)
        if assignment:
            yield section, assignment.group(1), assignment.group(2), index


def base_weights(path, text, keys):
    """The base config's values of `keys` in [stage.class_weight]; class_weight's `default` (else 1) for the rest."""
    values = {(s, k): v for s, k, v, _ in _sections(text.splitlines())}
    stages = [s.strip() for s in values.get(("pipeline", "stages"), "").split(",")]
    if "class_weight" not in stages or not any(s == SECTION for s, _ in values):
        raise SweepError(f"{path}: no class_weight stage to tune ([pipeline] stages must list class_weight and "
                         f"[{SECTION}] must exist)")
    weights = {}
    for key in keys:
        raw = values.get((SECTION, key), values.get((SECTION, "default"), "1"))
        try:
            weights[key] = float(raw)
        except ValueError:
            raise SweepError(f"{path}: [{SECTION}] {key} = {raw} is not a number") from None
    return weights


def with_weights(text, weights):
    """The config text with the given [stage.class_weight] keys set (replaced in place, else appended)."""
    lines = text.splitlines()
    where = {k: i for s, k, _, i in _sections(lines) if s == SECTION}
    section_end = max(i for s, _, _, i in _sections(lines) if s == SECTION) + 1
    missing = []
    for key, value in weights.items():
        if key in where:
            lines[where[key]] = f"{key} = {value:g}"
        else:
            missing.append(f"{key} = {value:g}")
    lines[section_end:section_end] = missing
    return "\n".join(lines) + "\n"


def candidate_label(weights):
    return "w" + hashlib.sha1(json.dumps(weights, sort_keys=True).encode()).hexdigest()[:10]


class SweepEvaluator:
    """Objective of candidate weights: the mean over the training runs of its error relative to the start's."""

    def __init__(self, args, base_text, work):
        self.args, self.base_text, self.work = args, base_text, work
        self.sweep = os.path.join(work, "sweep")
        self.candidates = []  # config files in the order first evaluated (the plan lists them all)
        self.reference = None  # (scenario, seed) -> the start's error

    def __call__(self, weight_sets):
        files = [self._write_candidate(w) for w in weight_sets]
        for path in files:
            if path not in self.candidates:
                self.candidates.append(path)
        self._run()
        errors = self._errors()
        if self.reference is None:
            self.reference = errors[candidate_label(weight_sets[0])]
        return [self._relative(errors[candidate_label(w)]) for w in weight_sets]

    def _write_candidate(self, weights):
        path = os.path.join(self.work, "candidates", candidate_label(weights) + ".ini")
        if not os.path.isfile(path):
            write_text_atomic(path, with_weights(self.base_text, weights))
        return path

    def _run(self):
        a = self.args
        seeds = plan.parse_seeds(a.seeds) if a.seeds else []
        bin_dir = tools.check_bin_dir(a.bin_dir or tools.default_bin_dir())
        jobs = plan.expand_jobs(a.sequences, self.candidates, seeds, a.set or [],
                                configs_mod.config_dirs(bin_dir, a.config_dir))
        plan.write_plan(self.sweep, jobs, {"bin_dir": bin_dir, "threads": a.threads,
                                           "cache_dir": os.path.abspath(a.cache or os.path.join(self.sweep, "sequences"))})
        if run.command_run(argparse.Namespace(**dict(vars(a), sweep=self.sweep))) != 0:
            raise SweepError("jobs failed (listed above); fix them and run swicp_tune again (finished jobs are kept)",
                             exit_code=EXIT_FAILED_JOBS)

    def _errors(self):
        _, runs, missing = collect.load_results(self.sweep)
        if missing:
            raise SweepError(f"{len(missing)} jobs have no result (see 'swicp_sweep status {self.sweep}')",
                             exit_code=EXIT_FAILED_JOBS)
        errors = {}
        for r in runs:
            job = r["job"]
            if self.args.objective == "t_err" and not r["has_segments"]:
                raise SweepError(f"{job['id']}: no 100 m segment, so no KITTI error (longer sequences, or "
                                 f"--objective ate)")
            value = r["t_err"] if self.args.objective == "t_err" else r["ate_m"]
            errors.setdefault(job["config"], {})[(job["scenario"], job["seed"])] = value
        return errors

    def _relative(self, errors):
        ratios = [errors[k] / self.reference[k] if self.reference[k] > 0 else 1.0 for k in self.reference]
        return sum(ratios) / len(ratios)


def write_trace(path, keys, trace):
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["round", "step", "candidate", "objective", "accepted"] + list(keys))
        for row in trace:
            out.writerow([row["round"], "" if row["step"] is None else f"{row['step']:.4g}",
                          candidate_label(row["weights"]), f"{row['objective']:.6f}", int(row["accepted"])]
                         + [f"{row['weights'][k]:g}" for k in keys])


def _header(args, keys, start_value, best_value, trace_path, runs):
    return (f"# Tuned by swicp_tune (docs/sweep.md): compass search over [{SECTION}] {', '.join(keys)};\n"
            f"# objective: mean {args.objective} relative to the start over {runs} training runs\n"
            f"# ({' '.join(args.sequences)}{f', seeds {args.seeds}' if args.seeds else ''}): "
            f"{start_value:.4f} -> {best_value:.4f}.\n"
            f"# Search trace: {os.path.basename(trace_path)}. Check it on held-out seeds before using it.\n")


def _parser():
    p = argparse.ArgumentParser(prog="swicp_tune", description="tune class weights on training sequences")
    p.add_argument("--sequences", nargs="+", required=True, metavar="SPEC", help="as swicp_sweep's --sequences")
    p.add_argument("--seeds", help="training seeds of simulated sequences without seed=, e.g. 391-393")
    p.add_argument("--base", required=True, help="config to start from: FILE.ini or NAME; needs a class_weight stage")
    p.add_argument("--out", required=True, help="the tuned INI (the trace goes beside it: OUT.trace.csv)")
    p.add_argument("--keys", help="comma-separated class_weight keys to tune (default: every category.<name>)")
    p.add_argument("--classes", help="comma-separated class names to tune per class as well (class.<name>)")
    p.add_argument("--objective", choices=("t_err", "ate"), default="t_err",
                   help="KITTI translational error (default), or ATE for sequences shorter than 100 m")
    p.add_argument("--step", type=float, default=2.0, help="first multiplicative step (default 2)")
    p.add_argument("--min-step", type=float, default=1.2, help="stop below this step (default 1.2)")
    p.add_argument("--min-weight", type=float, default=0.02)
    p.add_argument("--max-weight", type=float, default=4.0)
    p.add_argument("--tolerance", type=float, default=0.001, help="smallest relative gain that moves (default 0.001)")
    p.add_argument("--max-rounds", type=int, default=10)
    p.add_argument("--work", help="folder of the candidates and their sweep (default OUT.d)")
    p.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE", help="override for every run")
    p.add_argument("--bin-dir", help="folder of swicp_odometry/swicp_simulate (default: next to swicp_tune)")
    p.add_argument("--config-dir", help="extra folder to look NAME configs up in")
    p.add_argument("--cache", help="simulated sequences, shareable with sweeps (default WORK/sweep/sequences)")
    p.add_argument("--threads", type=int, default=1)
    add_run_options(p)
    return p


def _keys(args):
    keys = [k.strip() for k in args.keys.split(",")] if args.keys else [f"category.{c}" for c in CATEGORIES]
    keys += [f"class.{c.strip()}" for c in args.classes.split(",")] if args.classes else []
    for key in keys:
        if not key.startswith(("category.", "class.")):
            raise SweepError(f"--keys: '{key}' is not category.<name> or class.<name>")
    return keys


def _base_file(args):
    config = configs_mod.parse_config(args.base)
    if config["overrides"]:
        raise SweepError(f"--base {args.base}: give a file or a name without +overrides")
    bin_dir = args.bin_dir or tools.default_bin_dir()
    ontologies = {specs.parse_spec(s)["ontology"] for s in args.sequences}
    files = {configs_mod.resolve_config_file(config, o, configs_mod.config_dirs(bin_dir, args.config_dir))
             for o in ontologies}
    if len(files) != 1:
        raise SweepError(f"--base {args.base}: the sequences' datasets name {len(files)} files; give one FILE.ini")
    return files.pop()


def tune(args):
    base = _base_file(args)
    with open(base) as f:
        base_text = f.read()
    keys = _keys(args)
    start = base_weights(base, base_text, keys)
    work = os.path.abspath(args.work or args.out + ".d")
    evaluator = SweepEvaluator(args, base_text, work)
    best, best_value, trace = compass_search(
        start, evaluator, step=args.step, min_step=args.min_step, low=args.min_weight, high=args.max_weight,
        tolerance=args.tolerance, max_rounds=args.max_rounds,
        report=lambda line: print(f"swicp_tune: {line}", flush=True))
    trace_path = args.out + ".trace.csv"
    write_trace(trace_path, keys, trace)
    write_text_atomic(args.out, _header(args, keys, trace[0]["objective"], best_value, trace_path,
                                        len(evaluator.reference)) + with_weights(base_text, best))
    print(f"swicp_tune: wrote {args.out} ({', '.join(f'{k} = {best[k]:g}' for k in keys)}; "
          f"objective {best_value:.4f} of the start's) and {trace_path}")
    return 0


def main(argv=None):
    args = _parser().parse_args(argv)
    return run_tool("swicp_tune", tune, args, "finished runs are kept, run the same command again to resume")
