"""Reading the finished jobs' results (metrics.json, frames.csv) into one record per run."""
import csv
import os
import statistics

from . import layout, specs
from .errors import SweepError
from .fileio import read_json


def sequence_folder(plan, job):
    if job["sequence"]["kind"] == "real":
        return job["sequence"]["path"]
    return os.path.join(plan["cache_dir"], specs.cache_key(job["sequence"]))


def read_frames(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def load_run(sweep, plan, job):
    out = layout.output_dir(sweep, job["id"])
    metrics_path = os.path.join(out, "metrics.json")
    if not os.path.isfile(metrics_path):
        raise SweepError(f"{metrics_path}: missing (the sequence has no ground truth, so there is nothing to "
                         f"report)", exit_code=1)
    metrics = read_json(metrics_path)
    frames = read_frames(os.path.join(out, "frames.csv"))
    run = {"job": job, "out": out, "sequence_dir": sequence_folder(plan, job), "frames": len(frames),
           "fallbacks": sum(int(f["fallback"]) for f in frames),
           "median_cpu_ms": statistics.median(float(f["cpu_ms"]) for f in frames) if frames else None}
    run.update(metrics_record(metrics))
    return run


def metrics_record(metrics):
    """The numbers the report uses from one swicp_eval/swicp_odometry metrics.json (docs/metrics.md)."""
    kitti = metrics["kitti"]
    return {"has_segments": bool(kitti["has_segments"]), "segments": kitti["segment_count"],
            "t_err": kitti["translation_percent"], "r_err": kitti["rotation_deg_per_100m"],
            "per_length": kitti["per_length"], "path_m": metrics["path_length_m"],
            "ate_m": metrics["ate"]["position_m"]["rmse"], "rpe_m": metrics.get("rpe", {}).get(
                "translation_m", {}).get("rmse")}


def load_results(sweep):
    """(plan, runs of the done jobs, jobs that are not done)."""
    plan = layout.load_plan(sweep)
    jobs = layout.load_jobs(sweep)
    runs, missing = [], []
    for job in jobs:
        if layout.job_state(sweep, job) == "done":
            runs.append(load_run(sweep, plan, job))
        else:
            missing.append(job)
    return plan, runs, missing


def pooled_kitti(runs):
    """KITTI averages over all segments of several runs pooled (segment-weighted, as the benchmark)."""
    with_segments = [r for r in runs if r["has_segments"]]
    count = sum(r["segments"] for r in with_segments)
    if count == 0:
        return None
    return {"segments": count,
            "t_err": sum(r["t_err"] * r["segments"] for r in with_segments) / count,
            "r_err": sum(r["r_err"] * r["segments"] for r in with_segments) / count}


def pooled_per_length(runs):
    """[(length m, t_err %, r_err deg/100 m)] pooled over runs, lengths without segments left out."""
    rows = []
    lengths = [row["length_m"] for row in runs[0]["per_length"]] if runs else []
    for index, length in enumerate(lengths):
        cells = [r["per_length"][index] for r in runs if r["per_length"][index]["segment_count"] > 0]
        count = sum(c["segment_count"] for c in cells)
        if count:
            rows.append((length, sum(c["translation_percent"] * c["segment_count"] for c in cells) / count,
                         sum(c["rotation_deg_per_100m"] * c["segment_count"] for c in cells) / count))
    return rows
