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


def statistics_table(comparisons):
    """comparisons: [(scenario, config, result of stats.compare)]."""
    lines = ["| scenario | config | seeds | mean Δ t_err vs uniform | bootstrap 95 % CI | signed-rank p | verdict |",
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


def runs_csv_rows(runs):
    header = ["scenario", "seed", "config", "t_err_percent", "r_err_deg_per_100m", "segments", "path_m", "ate_m",
              "frames", "fallbacks", "median_cpu_ms", "output"]
    rows = [[r["job"]["scenario"], r["job"]["seed"], r["job"]["config"], r["t_err"], r["r_err"], r["segments"],
             r["path_m"], r["ate_m"], r["frames"], r["fallbacks"], r["median_cpu_ms"], r["out"]] for r in runs]
    return header, rows
