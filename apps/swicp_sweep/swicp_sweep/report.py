"""`report`: paper-format tables, statistics against uniform, train/held-out selection and plots."""
import csv
import os
import sys

from . import collect, plots, stats, tables
from .errors import SweepError, EXIT_FAILED_JOBS
from .plan import parse_seeds

MAX_RUN_ROWS = 60  # above this the per-run table is left to runs.csv


def _seed_set(text):
    return set(parse_seeds(text)) if text else None


def choose_on_training(runs, scenarios, configs, train_seeds):
    """Per scenario, the config with the lowest mean t_err over the training seeds (all of them run)."""
    choices = []
    for scenario in scenarios:
        means = {}
        for config in configs:
            errors = {seed: value for seed, value in tables.per_seed_errors(runs, scenario, config).items()
                      if seed in train_seeds}
            if set(errors) == train_seeds:
                means[config] = stats.mean(list(errors.values()))
        if means:
            best = min(means, key=means.get)
            choices.append((scenario, best, means[best], len(train_seeds)))
    return choices


def _best_reported(runs, scenario, configs, baseline):
    scores = {c: collect.pooled_kitti([r for r in runs if r["job"]["scenario"] == scenario and r["job"]["config"] == c])
              for c in configs if c != baseline}
    scores = {c: v["t_err"] for c, v in scores.items() if v}
    return min(scores, key=scores.get) if scores else baseline


def _check_complete(missing, partial):
    for job in missing:
        print(f"swicp_sweep: missing result {job['id']} (not run, or failed: see 'swicp_sweep run')", file=sys.stderr)
    if missing and not partial:
        raise SweepError(f"{len(missing)} jobs have no result; run them, or give --partial to report without them "
                         f"(they are then listed in the report)", exit_code=EXIT_FAILED_JOBS)


def command_report(args):
    sweep = os.path.abspath(args.sweep)
    _, runs, missing = collect.load_results(sweep)
    _check_complete(missing, args.partial)
    train, test = _seed_set(args.train_seeds), _seed_set(args.test_seeds)
    if train and test and train & test:
        raise SweepError(f"--train-seeds and --test-seeds share seeds {sorted(train & test)}")
    configs = tables.order_configs(list(dict.fromkeys(r["job"]["config"] for r in runs)))
    if args.configs:
        unknown = [c for c in args.configs if c not in configs]
        if unknown:
            raise SweepError(f"--configs: {', '.join(unknown)} not in the sweep (it has {', '.join(configs)})")
        configs = tables.order_configs(args.configs)
    runs = [r for r in runs if r["job"]["config"] in configs]
    scenarios = list(dict.fromkeys(r["job"]["scenario"] for r in runs))
    choices = choose_on_training(runs, scenarios, configs, train) if train else []
    reported = [r for r in runs if test is None or r["job"]["seed"] is None or r["job"]["seed"] in test]
    note = ""
    if train and test is None:
        held_out = [r for r in reported if r["job"]["seed"] is None or r["job"]["seed"] not in train]
        # A selection-only sweep (all seeds are training seeds) shows the training runs, and says so.
        reported, note = (held_out, "") if held_out else (reported, "No held-out seeds: the tables show the "
                                                                    "training seeds themselves.\n")
    if not reported:
        raise SweepError(f"{sweep}: no finished run matches the seeds asked for")
    out = os.path.abspath(args.out or os.path.join(sweep, "report"))
    os.makedirs(out, exist_ok=True)
    text = _markdown(sweep, reported, configs, scenarios, choices, missing, args, out, note)
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write(text)
    _write_csv(os.path.join(out, "runs.csv"), reported)
    sys.stdout.write(text)
    print(f"swicp_sweep: report in {os.path.join(out, 'report.md')}", file=sys.stderr)
    return 0


def _markdown(sweep, runs, configs, scenarios, choices, missing, args, out, note=""):
    seeds = sorted({r["job"]["seed"] for r in runs if r["job"]["seed"] is not None})
    parts = [f"# swicp_sweep report: {sweep}\n",
             f"Seeds reported: {', '.join(map(str, seeds)) or 'none (real sequences)'}"
             + (f"; configs chosen on training seeds {args.train_seeds}" if choices else "") + ".\n" + note]
    if missing:
        parts.append("**Missing results** (not in any table): " + ", ".join(j["id"] for j in missing) + "\n")
    parts.append("## Drift: rotation °/100 m / translation %, KITTI segments pooled over seeds (best in bold)\n")
    parts.append(tables.paper_table(runs, configs, scenarios))
    seeded = [s for s in scenarios if any(r["job"]["seed"] is not None for r in runs if r["job"]["scenario"] == s)]
    if seeded:
        parts.append("\n## Per seed: t_err % (lowest mean in bold)\n")
        parts.append("\n".join(tables.per_seed_table(runs, s, configs) for s in seeded))
    if len(runs) <= MAX_RUN_ROWS:
        parts.append("\n## Runs\n")
        parts.append(tables.runs_table(runs, configs))
    else:
        parts.append(f"\n{len(runs)} runs: every number of every run is in runs.csv.\n")
    if choices:
        parts.append("\n## Chosen on the training seeds (lowest mean t_err over them)\n")
        parts.append(tables.selection_table(choices))
    comparisons = _comparisons(runs, seeded, configs, args.baseline)
    if comparisons:
        parts.append(f"\n## Against {args.baseline}: paired relative difference of t_err per seed\n")
        parts.append("An improvement is claimed only when the 95 % bootstrap interval lies below zero.\n\n")
        parts.append(tables.statistics_table(comparisons, args.baseline))
    if not args.no_plots:
        parts.append(_plots_section(runs, configs, scenarios, choices, args.baseline, out))
    return "\n".join(parts)


def _comparisons(runs, seeded_scenarios, configs, baseline):
    """[(scenario, config, stats.compare result)] for every config against the baseline, paired by seed."""
    found = []
    for scenario in seeded_scenarios:
        reference = tables.per_seed_errors(runs, scenario, baseline)
        if not reference:
            continue
        for config in configs:
            if config != baseline:
                found.append((scenario, config, stats.compare(tables.per_seed_errors(runs, scenario, config),
                                                              reference)))
    return found


def _plots_section(runs, configs, scenarios, choices, baseline, out):
    chosen = {scenario: config for scenario, config, _, _ in choices}
    lines = ["\n## Plots\n"]
    for scenario in scenarios:
        mine = [r for r in runs if r["job"]["scenario"] == scenario]
        best = chosen.get(scenario) or _best_reported(runs, scenario, configs, baseline)
        for caption, name in plots.scenario_plots(os.path.join(out, "plots"), scenario, mine, best, baseline):
            lines.append(f"- [{caption}](plots/{name})")
    return "\n".join(lines) + "\n"


def _write_csv(path, runs):
    header, rows = tables.runs_csv_rows(runs)
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows(rows)
