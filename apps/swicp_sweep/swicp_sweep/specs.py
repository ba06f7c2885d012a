"""Sequence specifications: simulator specs (`sim:SCENARIO:key=value...`) and real sequence folders.

Grammar (docs/sweep.md):
    sim:SCENARIO[:key=value]...   SCENARIO: urban | urban-dynamic | highway | offroad
        seed=N          one seed (otherwise the plan's --seeds are used, one job each)
        frames=N        number of scans (10 Hz)
        trajectory=F    drive along these KITTI camera-frame poses
        length=M        with trajectory=: as many frames as reach M metres of path (capped at the file)
        sensor=S, labels=gt|predicted, platform=P, rate=HZ, ideal-sensor=1, skew=1,
        no-point-times=1   passed to swicp_simulate
        name=LABEL      column label (default SCENARIO, or SCENARIO-<trajectory stem>)
    PATH                a sequence folder on disk (KITTI/SemanticKITTI, RELLIS-3D, PCD); run once, no seed
"""
import hashlib
import json
import math
import os

from .errors import SweepError

SCENARIOS = ("urban", "urban-dynamic", "highway", "offroad")
PASSED_KEYS = ("sensor", "labels", "platform", "rate")  # handed to swicp_simulate as --KEY VALUE
FLAG_KEYS = ("ideal-sensor", "skew", "no-point-times")  # handed to swicp_simulate as --KEY when =1
SIM_KEYS = ("seed", "frames", "trajectory", "length", "name") + FLAG_KEYS + PASSED_KEYS
INT_KEYS = ("seed", "frames")


def parse_spec(text):
    """Returns a dict describing one spec; seeds are expanded later by the plan."""
    if text.startswith("sim:"):
        return _parse_sim(text)
    folder = os.path.abspath(text)
    if not os.path.isdir(folder):
        raise SweepError(f"{text}: not a sequence folder and not a 'sim:SCENARIO[:key=value...]' spec")
    return {"kind": "real", "path": folder, "label": os.path.basename(folder.rstrip("/")),
            "ontology": _ontology_of_folder(folder)}


def _parse_sim(text):
    parts = text.split(":")
    scenario = parts[1] if len(parts) > 1 else ""
    if scenario not in SCENARIOS:
        raise SweepError(f"{text}: unknown scenario '{scenario}' (one of {', '.join(SCENARIOS)})")
    spec = {"kind": "sim", "scenario": scenario}
    for part in parts[2:]:
        key, sep, value = part.partition("=")
        if not sep or key not in SIM_KEYS:
            raise SweepError(f"{text}: '{part}' is not key=value with key one of {', '.join(SIM_KEYS)}")
        spec[key] = _sim_value(text, key, value)
    _resolve_frames(text, spec)
    spec["label"] = spec.pop("name", None) or _default_label(spec)
    spec["ontology"] = "rellis3d" if scenario == "offroad" else "semantickitti"
    return spec


def _sim_value(text, key, value):
    if key in INT_KEYS:
        if not value.isdigit():
            raise SweepError(f"{text}: {key}= must be a non-negative integer, not '{value}'")
        return int(value)
    if key in FLAG_KEYS:
        if value not in ("0", "1"):
            raise SweepError(f"{text}: {key}= must be 0 or 1, not '{value}'")
        return value == "1"
    if key == "length":
        try:
            return float(value)
        except ValueError:
            raise SweepError(f"{text}: length= must be metres, not '{value}'") from None
    if key == "trajectory":
        path = os.path.abspath(value)
        if not os.path.isfile(path):
            raise SweepError(f"{text}: trajectory file {value} not found")
        return path
    return value


def _resolve_frames(text, spec):
    if "length" in spec:
        if "trajectory" not in spec:
            raise SweepError(f"{text}: length= needs trajectory= (the path length of a free drive is not known)")
        if "frames" in spec:
            raise SweepError(f"{text}: give frames= or length=, not both")
        spec["frames"] = frames_for_length(spec["trajectory"], spec.pop("length"))
    if "frames" not in spec:
        raise SweepError(f"{text}: frames= (or trajectory= with length=) is required")
    if spec["frames"] < 1:
        raise SweepError(f"{text}: frames= must be at least 1")


def _default_label(spec):
    if "trajectory" in spec:
        return spec["scenario"] + "-" + os.path.splitext(os.path.basename(spec["trajectory"]))[0]
    return spec["scenario"]


def _ontology_of_folder(folder):
    if os.path.isdir(os.path.join(folder, "os1_cloud_node_kitti_bin")) or "rellis" in folder.lower():
        return "rellis3d"
    return "semantickitti"


def read_kitti_positions(path):
    """Camera-frame positions (x, y, z) of a KITTI pose file; errors name the file and line."""
    positions = []
    with open(path) as f:
        for number, line in enumerate(f, start=1):
            if not line.strip():
                continue
            values = line.split()
            if len(values) != 12:
                raise SweepError(f"{path}:{number}: expected 12 numbers (a row-major 3x4 pose), found {len(values)}")
            try:
                positions.append((float(values[3]), float(values[7]), float(values[11])))
            except ValueError:
                raise SweepError(f"{path}:{number}: not a number in the pose") from None
    return positions


def frames_for_length(path, metres):
    """Frames needed so that one KITTI segment of `metres` fits (path > metres), capped at the file."""
    positions = read_kitti_positions(path)
    travelled = 0.0
    for i in range(1, len(positions)):
        travelled += math.dist(positions[i], positions[i - 1])
        if travelled > metres:
            return i + 1
    return len(positions)


def with_seed(spec, seed):
    """The spec of one simulated sequence: its own seed wins over the plan's."""
    concrete = dict(spec)
    if concrete["kind"] == "sim" and "seed" not in concrete:
        concrete["seed"] = seed
    return concrete


def cache_key(spec):
    """A readable, unique folder name for one simulated sequence."""
    parts = [spec["scenario"], f"s{spec['seed']}", f"f{spec['frames']}"]
    if "trajectory" in spec:
        parts.append("traj-" + os.path.splitext(os.path.basename(spec["trajectory"]))[0])
    for key in PASSED_KEYS:
        if key in spec:
            parts.append(f"{key}-{spec[key]}")
    for key in FLAG_KEYS:
        if spec.get(key):
            parts.append(key)
    # The hash tells apart trajectories with the same file name in different folders.
    identity = json.dumps(simulate_arguments(spec, ""), sort_keys=True).encode()
    return "_".join(parts) + "_" + hashlib.sha1(identity).hexdigest()[:8]


def simulate_arguments(spec, out):
    args = ["--scenario", spec["scenario"], "--frames", str(spec["frames"]), "--seed", str(spec["seed"]),
            "--out", out]
    if "trajectory" in spec:
        args += ["--trajectory", spec["trajectory"]]
    for key in PASSED_KEYS:
        if key in spec:
            args += ["--" + key, spec[key]]
    for key in FLAG_KEYS:
        if spec.get(key):
            args.append("--" + key)
    return args
