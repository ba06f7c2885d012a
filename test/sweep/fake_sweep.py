"""A planned sweep whose job outputs are written by the test, so report's numbers are known exactly."""
import json
import math
import os

from swicp_sweep import layout, specs

CATEGORIES = ("structure", "road", "ground", "vegetation", "vehicle", "dynamic", "void")
FRAMES_HEADER = ("frame,points_in,points_used,correspondences,iterations,"
                 + ",".join("weight_" + c for c in CATEGORIES)
                 + ",runtime_ms,fallback,fallback_reason,degenerate,map_reset,threshold_m,rms_residual_m,"
                   "eigen_ratio,cpu_ms")


def pose_line(x, z, yaw=0.0):
    c, s = math.cos(yaw), math.sin(yaw)
    return f"{c} 0 {s} {x} 0 1 0 0 {-s} 0 {c} {z}\n"


def metrics(t_err, r_err, segments):
    per_length = [{"length_m": 100.0 * (i + 1), "segment_count": segments // 8 + (1 if i < segments % 8 else 0),
                   "translation_percent": t_err * (0.8 + 0.05 * i), "rotation_deg_per_100m": r_err}
                  for i in range(8)]
    # The overall mean is the segment-weighted mean of the rows, as in a real metrics.json.
    t_all = sum(r["translation_percent"] * r["segment_count"] for r in per_length) / segments
    return {"kitti": {"has_segments": True, "message": None, "segment_count": segments,
                      "translation_percent": t_all, "rotation_deg_per_100m": r_err, "per_length": per_length},
            "path_length_m": 900.0, "pose_count": 20,
            "ate": {"poses": 20, "position_m": {"count": 20, "rmse": 0.1, "mean": 0.1, "median": 0.1, "max": 0.2}}}


def write_job_output(sweep, plan, job, t_err, r_err, segments):
    out = layout.output_dir(sweep, job["id"])
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "metrics.json"), "w") as f:
        json.dump(metrics(t_err, r_err, segments), f)
    with open(os.path.join(out, "poses.txt"), "w") as f:
        f.writelines(pose_line(0.01 * i * t_err, 5.0 * i, 0.001 * i) for i in range(20))
    rows = [FRAMES_HEADER] + [f"{i},1000,900,800,5," + ",".join(str(100 + 10 * k + i) for k in range(7))
                              + f",{20 + i % 3}.0,0,,0,0,1.0,0.05,0.2,{18 + i % 3}.0" for i in range(20)]
    with open(os.path.join(out, "frames.csv"), "w") as f:
        f.write("\n".join(rows) + "\n")
    truth = os.path.join(plan["cache_dir"], specs.cache_key(job["sequence"]))
    os.makedirs(truth, exist_ok=True)
    with open(os.path.join(truth, "poses.txt"), "w") as f:
        f.writelines(pose_line(0.0, 5.0 * i) for i in range(20))
    with open(layout.done_marker(sweep, job["id"]), "w") as f:
        json.dump({"fingerprint": layout.job_fingerprint(job)}, f)
