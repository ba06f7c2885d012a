"""Markdown tables: the paper-format drift table and the statistics table against uniform."""
from . import collect

BASELINE = "uniform"


def order_configs(configs):
    """uniform and hard_filter first (the two references), then the others as planned."""
    first = [c for c in (BASELINE, "hard_filter") if c in configs]
    return first + [c for c in configs if c not in first]


def _bold_if(text, bold):
    return f"**{text}**" if bold else text


def paper_table(runs, configs, scenarios):
    """Rows configs, columns scenarios + average; cells 'r_err / t_err', the best of each in bold."""
    columns = scenarios + ["average"]
    cells = {}
    for config in configs:
        mine = [r for r in runs if r["job"]["config"] == config]
        for column in columns:
            chosen = mine if column == "average" else [r for r in mine if r["job"]["scenario"] == column]
            cells[config, column] = collect.pooled_kitti(chosen)
    lines = ["| config | " + " | ".join(columns) + " |", "|---|" + "---|" * len(columns)]
    for config in configs:
        row = [config]
        for column in columns:
            row.append(_cell(cells, configs, config, column))
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def _cell(cells, configs, config, column):
    value = cells[config, column]
    if value is None:
        return "n/a"
    others = [cells[c, column] for c in configs if cells[c, column] is not None]
    best_r = min(v["r_err"] for v in others)
    best_t = min(v["t_err"] for v in others)
    # Bold compares the printed digits, so that equal-looking numbers are both bold.
    r_text, t_text = f"{value['r_err']:.3f}", f"{value['t_err']:.3f}"
    return (_bold_if(r_text, r_text == f"{best_r:.3f}") + " / " + _bold_if(t_text, t_text == f"{best_t:.3f}"))


def per_seed_errors(runs, scenario, config):
    return {r["job"]["seed"]: r["t_err"] for r in runs
            if r["job"]["scenario"] == scenario and r["job"]["config"] == config and r["has_segments"]}


def statistics_table(comparisons, baseline="uniform"):
    """comparisons: [(scenario, config, result of stats.compare)] against `baseline`."""
    lines = [f"| scenario | config | seeds | mean Δ t_err vs {baseline} | bootstrap 95 % CI | signed-rank p | verdict |",
             "|---|---|---|---|---|---|---|"]
    for scenario, config, result in comparisons:
        mean = "n/a" if result["mean"] is None else f"{100 * result['mean']:+.1f} %"
        ci = "n/a" if result["ci"] is None else f"[{100 * result['ci'][0]:+.1f}, {100 * result['ci'][1]:+.1f}] %"
        p = "n/a" if result["p_value"] is None else f"{result['p_value']:.3g}"
        lines.append(f"| {scenario} | {config} | {result['n']} | {mean} | {ci} | {p} | {result['verdict']} |")
    return "\n".join(lines) + "\n"


def selection_table(choices):
    """choices: [(scenario, config, mean t_err over the training seeds, seed count)]."""
    lines = ["| scenario | chosen on training seeds | mean t_err % (training) | training seeds |", "|---|---|---|---|"]
    for scenario, config, value, count in choices:
        lines.append(f"| {scenario} | {config} | {value:.3f} | {count} |")
    return "\n".join(lines) + "\n"


def _mean(values):
    values = [v for v in values if v is not None]
    return sum(values) / len(values) if values else None


def _fmt(value, digits=3):
    return "n/a" if value is None else f"{value:.{digits}f}"


def per_seed_table(runs, scenario, configs):
    """One scenario: t_err per seed, the means over seeds (lowest mean t_err in bold), fallbacks."""
    mine = [r for r in runs if r["job"]["scenario"] == scenario]
    seeds = sorted({r["job"]["seed"] for r in mine})
    lines = [f"| {scenario} | " + " | ".join(f"seed {s}" for s in seeds)
             + " | mean t_err % | mean r_err °/100 m | mean ATE m | fallbacks |", "|---|" + "---|" * (len(seeds) + 4)]
    rows = []
    for config in configs:
        by_seed = {r["job"]["seed"]: r for r in mine if r["job"]["config"] == config}
        if by_seed:
            rows.append((config, by_seed, _mean([by_seed[s]["t_err"] for s in seeds if s in by_seed])))
    best = min((m for _, _, m in rows if m is not None), default=None)
    for config, by_seed, mean_t in rows:
        cells = [_fmt(by_seed[s]["t_err"]) if s in by_seed else "missing" for s in seeds]
        runs_of = list(by_seed.values())
        cells += [_bold_if(_fmt(mean_t), mean_t is not None and _fmt(mean_t) == _fmt(best)),
                  _fmt(_mean([r["r_err"] for r in runs_of])), _fmt(_mean([r["ate_m"] for r in runs_of])),
                  str(sum(r["fallbacks"] for r in runs_of))]
        lines.append(f"| {config} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def runs_table(runs, configs):
    """Every run: the long-run table (path, segments, drift, ATE, RPE, fallbacks, median CPU per frame)."""
    lines = ["| sequence | seed | config | path m | segments | t_err % | r_err °/100 m | ATE rmse m | RPE rmse m "
             "| fallbacks | median CPU ms/frame |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    order = {c: i for i, c in enumerate(configs)}
    for r in sorted(runs, key=lambda r: (r["job"]["scenario"], r["job"]["seed"] or 0, order[r["job"]["config"]])):
        job = r["job"]
        lines.append(f"| {job['scenario']} | {job['seed'] if job['seed'] is not None else '-'} | {job['config']} | "
                     f"{r['path_m']:.0f} | {r['segments']} | {_fmt(r['t_err'])} | {_fmt(r['r_err'])} | "
                     f"{_fmt(r['ate_m'])} | {_fmt(r['rpe_m'], 4)} | {r['fallbacks']} | {_fmt(r['median_cpu_ms'], 1)} |")
    return "\n".join(lines) + "\n"


def runs_csv_rows(runs):
    header = ["scenario", "seed", "config", "t_err_percent", "r_err_deg_per_100m", "segments", "path_m", "ate_m",
              "frames", "fallbacks", "median_cpu_ms", "output"]
    rows = [[r["job"]["scenario"], r["job"]["seed"], r["job"]["config"], r["t_err"], r["r_err"], r["segments"],
             r["path_m"], r["ate_m"], r["frames"], r["fallbacks"], r["median_cpu_ms"], r["out"]] for r in runs]
    return header, rows
