"""The report's plots: trajectories, drift versus segment length, weight mass and reported state over time,
runtime."""
import os
import re

from . import collect, specs, svgplot

CATEGORIES = ("structure", "road", "ground", "vegetation", "vehicle", "dynamic", "void")


def top_view_axes(positions):
    """The two axes kept in a top view: the one along which the path varies least (the height) is dropped."""
    spans = [max(p[a] for p in positions) - min(p[a] for p in positions) for a in range(3)]
    dropped = spans.index(min(spans))
    return [a for a in range(3) if a != dropped]


def trajectory_plot(path, title, ground_truth_file, estimates):
    """estimates: [(name, poses.txt)]; the ground truth is cut to the estimate's length."""
    estimated = [(name, specs.read_kitti_positions(file)) for name, file in estimates]
    count = min(len(p) for _, p in estimated)
    truth = specs.read_kitti_positions(ground_truth_file)[:count]
    h, v = top_view_axes(truth)
    series = [("ground truth", [(p[h], p[v]) for p in truth])]
    series += [(name, [(p[h], p[v]) for p in positions]) for name, positions in estimated]
    svgplot.line_chart(path, title, f"{'xyz'[h]} [m]", f"{'xyz'[v]} [m]", series, equal_aspect=True)


def drift_plot(path, title, runs_by_config, column):
    """column 1: translation %, 2: rotation deg/100 m, against segment length (as the KITTI devkit)."""
    series = [(config, [(row[0], row[column]) for row in collect.pooled_per_length(runs)])
              for config, runs in runs_by_config]
    unit = "translation error [%]" if column == 1 else "rotation error [deg/100 m]"
    svgplot.line_chart(path, title, "segment length [m]", unit, series, markers=True)


def weight_mass_plot(path, title, frames):
    series = []
    for category in CATEGORIES:
        key = "weight_" + category
        points = [(int(f["frame"]), float(f[key])) for f in frames if key in f]
        if any(y != 0 for _, y in points):
            series.append((category, points))
    svgplot.line_chart(path, title, "frame", "weight mass (sum of weights)", series)


def state_columns(frames):
    """frames.csv columns a weight stage reported ("<stage>.<name>", e.g. adaptive.lambda_vegetation)."""
    return [key for key in (frames[0] if frames else {}) if "." in key]


def state_plot(path, title, frames):
    """The reported state over the run, e.g. the adaptive plugin's lambda per category (empty cells skipped)."""
    series = [(key, [(int(f["frame"]), float(f[key])) for f in frames if f[key] not in ("", None)])
              for key in state_columns(frames)]
    svgplot.line_chart(path, title, "frame", "reported value (e.g. class weight)", series)


def runtime_plot(path, title, frames_by_config):
    series = [(config, [(int(f["frame"]), float(f["runtime_ms"])) for f in frames])
              for config, frames in frames_by_config]
    svgplot.line_chart(path, title, "frame", "runtime per frame [ms]", series)


def scenario_plots(folder, scenario, runs, best, baseline="uniform"):
    """All four plots of one scenario; returns [(caption, file name)]."""
    os.makedirs(folder, exist_ok=True)
    written = []
    shown = [c for c in dict.fromkeys([baseline, best]) if any(r["job"]["config"] == c for r in runs)]
    first_seed = sorted({r["job"]["seed"] for r in runs}, key=lambda s: (s is None, s))[0]
    example = {r["job"]["config"]: r for r in runs if r["job"]["seed"] == first_seed}
    seed_text = f" seed {first_seed}" if first_seed is not None else ""

    def emit(kind, caption, draw):
        name = f"{scenario}_{kind}.svg"
        draw(os.path.join(folder, name))
        written.append((caption, name))

    truth = os.path.join(example[shown[0]]["sequence_dir"], "poses.txt")
    if os.path.isfile(truth):
        emit("trajectory", f"{scenario}{seed_text}: trajectories (top view)", lambda p: trajectory_plot(
            p, f"{scenario}{seed_text}: ground truth, {', '.join(shown)}", truth,
            [(c, os.path.join(example[c]["out"], "poses.txt")) for c in shown if c in example]))
    by_config = [(c, [r for r in runs if r["job"]["config"] == c and r["has_segments"]])
                 for c in dict.fromkeys(r["job"]["config"] for r in runs)]
    by_config = [(c, rs) for c, rs in by_config if rs]
    if by_config:
        emit("drift_translation", f"{scenario}: translation drift vs segment length",
             lambda p: drift_plot(p, f"{scenario}: translation error vs segment length", by_config, 1))
        emit("drift_rotation", f"{scenario}: rotation drift vs segment length",
             lambda p: drift_plot(p, f"{scenario}: rotation error vs segment length", by_config, 2))
    frames = {c: collect.read_frames(os.path.join(example[c]["out"], "frames.csv")) for c in shown if c in example}
    if best in frames:
        emit("weight_mass", f"{scenario}{seed_text}: per-category weight mass ({best})",
             lambda p: weight_mass_plot(p, f"{scenario}{seed_text}: weight mass per category, {best}", frames[best]))
    # Every config whose stages report state gets its plot, not only the two shown above: the state of
    # an adaptive config is what explains it most when it is not the best.
    for config in example:
        config_frames = frames[config] if config in frames else collect.read_frames(
            os.path.join(example[config]["out"], "frames.csv"))
        if state_columns(config_frames):
            emit("state_" + re.sub(r"[^A-Za-z0-9._-]+", "-", config), f"{scenario}{seed_text}: weight-stage state over time ({config})",
                 lambda p, c=config, f=config_frames: state_plot(p, f"{scenario}{seed_text}: reported state, {c}", f))
    emit("runtime", f"{scenario}{seed_text}: runtime per frame",
         lambda p: runtime_plot(p, f"{scenario}{seed_text}: runtime per frame", list(frames.items())))
    return written
