#!/usr/bin/env python3
"""frame_realism.py FRAME.bin [FRAME.bin ...] [--json]: what a LiDAR frame looks like to the odometry, so a
simulated frame can be compared with a real one measured the same way.

Each FRAME is a KITTI-format scan (float32 x y z intensity); its labels are read from the sibling
`labels/` (SemanticKITTI) or `os1_cloud_node_semantickitti_label_id/` (RELLIS-3D) folder when present. Per frame it prints:
- the beam table of an organised 64 x 2048 Ouster frame (no-returns written as zeros): the elevation of
  every ring (median over its returns), the vertical field of view, and the fraction of rays returned;
- range percentiles of the returns;
- per raw class (3-15 m from the sensor, where both point density and noise are comparable between
  frames): the share of all returns and the surface roughness, the RMS distance of the points within
  0.5 m of a point from their best-fit plane (square root of the smallest covariance eigenvalue),
  median over the class.
Only numpy and scipy are needed (Debian: python3-numpy, python3-scipy).
"""
import argparse
import json
import os
import sys

import numpy as np
from scipy.spatial import cKDTree

OUSTER_RINGS = 64
OUSTER_COLUMNS = 2048
ROUGHNESS_RADIUS = 0.5
ROUGHNESS_MIN_NEIGHBOURS = 8
ROUGHNESS_RANGE = (3.0, 15.0)
ROUGHNESS_SAMPLES = 4000
# SemanticKITTI layout, then the RELLIS-3D release layout.
LABEL_FOLDERS = ("labels", "os1_cloud_node_semantickitti_label_id")


def read_frame(path):
    raw = np.fromfile(path, dtype=np.float32)
    if raw.size == 0 or raw.size % 4:
        sys.exit(f"frame_realism: {path}: size {raw.size * 4} bytes is not a positive multiple of 16")
    points = raw.reshape(-1, 4)
    labels = None
    stem = os.path.splitext(os.path.basename(path))[0] + ".label"
    candidates = [os.path.join(os.path.dirname(os.path.dirname(path)), d, stem) for d in LABEL_FOLDERS]
    label_path = next((c for c in candidates if os.path.exists(c)), None)
    if label_path is not None:
        labels = np.fromfile(label_path, dtype=np.uint32) & 0xFFFF
        if labels.size != len(points):
            sys.exit(f"frame_realism: {label_path}: {labels.size} labels for {len(points)} points")
    return points, labels


def ring_major(points, labels):
    """Organised Ouster frames are written either ring by ring or column by column: the layout whose rows
    have the smaller elevation spread is the ring layout."""
    candidates = []
    for order in ("rings", "columns"):
        if order == "rings":
            grid = points.reshape(OUSTER_RINGS, OUSTER_COLUMNS, 4)
            lab = None if labels is None else labels.reshape(OUSTER_RINGS, OUSTER_COLUMNS)
        else:
            grid = points.reshape(OUSTER_COLUMNS, OUSTER_RINGS, 4).transpose(1, 0, 2)
            lab = None if labels is None else labels.reshape(OUSTER_COLUMNS, OUSTER_RINGS).T
        elevation = np.degrees(np.arctan2(grid[:, :, 2], np.linalg.norm(grid[:, :, :2], axis=2)))
        returned = np.linalg.norm(grid[:, :, :3], axis=2) > 0.0
        spread = np.nanmedian([np.std(elevation[i][returned[i]]) if returned[i].sum() > 2 else np.nan
                               for i in range(OUSTER_RINGS)])
        candidates.append((spread, order, elevation, returned, lab))
    return min(candidates, key=lambda c: c[0])


def beam_table(points, labels):
    if len(points) != OUSTER_RINGS * OUSTER_COLUMNS:
        return None
    _, order, elevation, returned, _ = ring_major(points, labels)
    rings = [float(np.median(elevation[i][returned[i]])) if returned[i].any() else float("nan")
             for i in range(OUSTER_RINGS)]
    return {
        "layout": order,
        "elevations_deg": [round(e, 3) for e in rings],
        "fov_deg": [round(float(np.nanmin(rings)), 2), round(float(np.nanmax(rings)), 2)],
        "returned_fraction": round(float(returned.mean()), 3),
    }


def roughness(xyz, index, tree):
    neighbours = tree.query_ball_point(xyz[index], ROUGHNESS_RADIUS)
    if len(neighbours) < ROUGHNESS_MIN_NEIGHBOURS:
        return np.nan
    local = xyz[neighbours]
    eigen = np.linalg.eigvalsh(np.cov((local - local.mean(axis=0)).T))
    return float(np.sqrt(max(eigen[0], 0.0)))


def class_statistics(points, labels, rng):
    xyz = points[:, :3].astype(np.float64)
    rng_m = np.linalg.norm(xyz, axis=1)
    returned = rng_m > 0.0
    tree = cKDTree(xyz[returned])
    kept = xyz[returned]
    kept_labels = labels[returned] if labels is not None else np.zeros(len(kept), dtype=np.uint32)
    kept_range = rng_m[returned]
    window = (kept_range >= ROUGHNESS_RANGE[0]) & (kept_range <= ROUGHNESS_RANGE[1])
    stats = {}
    total = max(len(kept_labels), 1)
    for cls in np.unique(kept_labels):
        members = np.flatnonzero((kept_labels == cls) & window)
        if len(members) > ROUGHNESS_SAMPLES:
            members = rng.choice(members, ROUGHNESS_SAMPLES, replace=False)
        values = [roughness(kept, int(i), tree) for i in members]
        values = [v for v in values if np.isfinite(v)]
        stats[int(cls)] = {
            "share": round(float((kept_labels == cls).sum()) / total, 4),
            "roughness_m": round(float(np.median(values)), 4) if values else None,
            "sampled": len(values),
        }
    return stats


def describe(path):
    points, labels = read_frame(path)
    ranges = np.linalg.norm(points[:, :3], axis=1)
    returns = ranges[ranges > 0.0]
    return {
        "frame": path,
        "points": len(points),
        "beams": beam_table(points, labels),
        "range_percentiles_m": {str(q): round(float(np.percentile(returns, q)), 2) for q in (5, 50, 95, 99)},
        "classes": class_statistics(points, labels, np.random.default_rng(0)),
    }


def print_markdown(reports):
    print("| frame | returned | vertical FOV ° | range p5/p50/p95/p99 m |")
    print("|---|---|---|---|")
    for r in reports:
        b = r["beams"] or {}
        p = r["range_percentiles_m"]
        print(f"| {r['frame']} | {b.get('returned_fraction', '-')} | {b.get('fov_deg', '-')} | "
              f"{p['5']} / {p['50']} / {p['95']} / {p['99']} |")
    print()
    classes = sorted({c for r in reports for c in r["classes"]})
    print("| class | " + " | ".join(f"share, roughness cm ({i + 1})" for i in range(len(reports))) + " |")
    print("|---|" + "---|" * len(reports))
    for c in classes:
        cells = []
        for r in reports:
            s = r["classes"].get(c)
            if s is None:
                cells.append("-")
            else:
                rough = "-" if s["roughness_m"] is None else f"{100 * s['roughness_m']:.1f}"
                cells.append(f"{100 * s['share']:.1f} %, {rough}")
        print(f"| {c} | " + " | ".join(cells) + " |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("frames", nargs="+", help="KITTI-format .bin scans (labels/ beside velodyne/)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of markdown tables")
    args = parser.parse_args()
    for path in args.frames:
        if not os.path.isfile(path):
            sys.exit(f"frame_realism: {path}: no such file")
    reports = [describe(p) for p in args.frames]
    if args.json:
        print(json.dumps(reports, indent=1))
    else:
        print_markdown(reports)


if __name__ == "__main__":
    main()
