#!/usr/bin/env python3
"""pseudo_class_accuracy.py SEQUENCE [--frames N] [--spacing M]: how well the geometric pseudo-classes
(odometry.pseudo_classes) match a labelled sequence's own labels, per category of its ontology.

Each scan is cropped to 2-100 m and subsampled at --spacing (the first point per voxel, as the odometry's
map subset), classified with swicp.pseudo_classes, and its category compared with the category of the
point's true label. Prints a markdown confusion table (rows: truth, columns: pseudo-class category) and
per-category precision / recall. Needs the swicp Python package on PYTHONPATH (<build>/python).
"""
import argparse
import configparser
import os
import sys

import numpy as np

import swicp

CATEGORIES = ["structure", "road", "ground", "vegetation", "vehicle", "dynamic", "void"]


def category_table(ontology):
    """Raw semantic id -> category index, from configs/labels/<ontology>.ini."""
    here = os.path.dirname(os.path.abspath(__file__))
    path = os.path.join(here, "..", "configs", "labels", ontology + ".ini")
    ini = configparser.ConfigParser(inline_comment_prefixes="#")
    if not ini.read(path):
        sys.exit(f"pseudo_class_accuracy: {path}: cannot read the ontology")
    table = {}
    for key, value in ini["classes"].items():
        category = value.split(",")[1].strip()
        table[int(key)] = CATEGORIES.index(category)
    return table


def categories_of(labels, table):
    void = CATEGORIES.index("void")
    return np.array([table.get(int(l) & 0xFFFF, void) for l in labels], dtype=np.int64)


def subsample(points, spacing):
    ranges = np.linalg.norm(points[:, :3], axis=1)
    kept = np.flatnonzero((ranges >= 2.0) & (ranges <= 100.0))
    keys = np.floor(points[kept, :3] / spacing).astype(np.int64)
    _, first = np.unique(keys, axis=0, return_index=True)
    return kept[np.sort(first)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sequence")
    parser.add_argument("--frames", type=int, default=10, help="frames evaluated, evenly spread (default 10)")
    parser.add_argument("--spacing", type=float, default=0.8, help="subsample voxel (m); default 0.8, the "
                        "auto map voxel of a car scan")
    args = parser.parse_args()
    ds = swicp.datasets.open(args.sequence)
    table = category_table(ds.ontology)
    n = len(CATEGORIES)
    confusion = np.zeros((n, n), dtype=np.int64)
    picks = np.unique(np.linspace(0, len(ds) - 1, min(args.frames, len(ds))).round().astype(int))
    for i in picks:
        frame = ds[int(i)]
        if frame.labels is None:
            sys.exit(f"pseudo_class_accuracy: {args.sequence}: frame {i} has no labels to compare with")
        index = subsample(frame.points, args.spacing)
        points = np.ascontiguousarray(frame.points[index, :3])
        predicted, _ = swicp.pseudo_classes(points, args.spacing, ds.ontology)
        np.add.at(confusion, (categories_of(frame.labels[index], table), categories_of(predicted, table)), 1)
    print(f"{args.sequence}: {len(picks)} frames, {confusion.sum()} points at {args.spacing} m\n")
    print("| truth \\ pseudo | " + " | ".join(CATEGORIES) + " | recall |")
    print("|---" * (n + 2) + "|")
    for r, name in enumerate(CATEGORIES):
        total = confusion[r].sum()
        if total == 0:
            continue
        cells = " | ".join(f"{100.0 * c / total:.0f} %" for c in confusion[r])
        print(f"| {name} ({total}) | {cells} | {100.0 * confusion[r, r] / total:.0f} % |")
    precision = [f"{name} {100.0 * confusion[c, c] / confusion[:, c].sum():.0f} %"
                 for c, name in enumerate(CATEGORIES) if confusion[:, c].sum() > 0]
    print("\nprecision: " + ", ".join(precision))


if __name__ == "__main__":
    main()
