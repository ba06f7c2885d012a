"""Config arguments: `NAME_OR_FILE[+section.key=value]...`.

A bare NAME (e.g. `uniform`, `preset_a`) means `<ontology>/NAME.ini` of the sequence's dataset
(semantickitti for urban/highway and KITTI folders, rellis3d for off-road and RELLIS-3D), so the
same row name works across datasets. A name ending in .ini or containing '/' is a file.
"""
import os

from .errors import SweepError


def parse_config(text):
    base, *overrides = text.split("+")
    for assignment in overrides:
        if "=" not in assignment or "." not in assignment.partition("=")[0]:
            raise SweepError(f"{text}: override '{assignment}' is not section.key=value")
    is_file = base.endswith(".ini") or "/" in base
    name = os.path.splitext(os.path.basename(base))[0]
    return {"label": "+".join([name] + overrides), "base": os.path.abspath(base) if is_file else base,
            "is_file": is_file, "overrides": overrides}


def config_dirs(bin_dir, extra_dir=None):
    """Where NAME configs are looked up, in this order (as swicp_odometry's own search)."""
    dirs = []
    for candidate in (extra_dir, os.environ.get("SWICP_CONFIG_DIR"), os.environ.get("SWICP_SWEEP_DEFAULT_CONFIG_DIR"),
                      os.path.join(bin_dir, "..", "share", "swicp", "configs")):
        if candidate and os.path.isdir(candidate):
            dirs.append(os.path.abspath(candidate))
    return dirs


def resolve_config_file(config, ontology, dirs):
    if config["is_file"]:
        if not os.path.isfile(config["base"]):
            raise SweepError(f"{config['base']}: config file not found")
        return config["base"]
    relative = os.path.join(ontology, config["base"] + ".ini")
    for folder in dirs:
        candidate = os.path.join(folder, relative)
        if os.path.isfile(candidate):
            return candidate
    raise SweepError(f"{relative}: config not found (looked in {', '.join(dirs) or 'no config folder'}; "
                     f"give --config-dir)")
