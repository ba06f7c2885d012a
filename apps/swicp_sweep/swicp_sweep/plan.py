"""`plan`: sequences (or simulator specs) x seeds x configs, plus overrides, written as the job list."""
import hashlib
import json
import os
import re

from . import configs as configs_mod
from . import layout, specs, tools
from .errors import SweepError
from .fileio import write_json_atomic, write_text_atomic


def parse_seeds(text):
    """'21,22,25-30' -> [21, 22, 25, ..., 30]."""
    seeds = []
    for part in filter(None, (p.strip() for p in text.split(","))):
        low, sep, high = part.partition("-")
        if not low.isdigit() or (sep and not high.isdigit()):
            raise SweepError(f"--seeds: '{part}' is not a seed or a range A-B")
        seeds.extend(range(int(low), int(high) + 1) if sep else [int(low)])
    return seeds


def _safe(text):
    return re.sub(r"[^A-Za-z0-9._-]+", "-", text).strip("-")


def expand_jobs(spec_texts, config_texts, seeds, overrides, config_dirs):
    jobs = []
    parsed_configs = [configs_mod.parse_config(c) for c in config_texts]
    for text in spec_texts:
        spec = specs.parse_spec(text)
        needs_seeds = spec["kind"] == "sim" and "seed" not in spec
        if needs_seeds and not seeds:
            raise SweepError(f"{text}: no seed= in the spec and no --seeds given")
        for seed in (seeds if needs_seeds else [spec.get("seed")]):
            sequence = specs.with_seed(spec, seed)
            for config in parsed_configs:
                jobs.append(_job(sequence, config, overrides, config_dirs))
    _check_unique(jobs)
    return jobs


def _job(sequence, config, overrides, config_dirs):
    seed = sequence.get("seed")
    config_file = configs_mod.resolve_config_file(config, sequence["ontology"], config_dirs)
    job_id = _safe(f"{sequence['label']}" + (f"_s{seed}" if seed is not None else "") + f"_{config['label']}")
    # The config's content is part of the job: editing a preset re-runs its jobs on the next plan + run.
    with open(config_file, "rb") as f:
        config_sha1 = hashlib.sha1(f.read()).hexdigest()
    return {"id": job_id, "scenario": sequence["label"], "seed": seed, "config": config["label"],
            "config_file": config_file, "config_sha1": config_sha1,
            "overrides": list(overrides) + config["overrides"], "sequence": sequence}


def _check_unique(jobs):
    seen = {}
    for job in jobs:
        if job["id"] in seen:
            raise SweepError(f"two jobs would be '{job['id']}' (same sequence label, seed and config): "
                             f"give one of them name=LABEL")
        seen[job["id"]] = job


def write_plan(sweep, jobs, settings):
    os.makedirs(sweep, exist_ok=True)
    write_json_atomic(layout.plan_file(sweep), settings)
    write_text_atomic(layout.jobs_file(sweep), "".join(json.dumps(j, sort_keys=True) + "\n" for j in jobs))


def command_plan(args):
    sweep = os.path.abspath(args.sweep)
    bin_dir = tools.check_bin_dir(args.bin_dir or tools.default_bin_dir())
    dirs = configs_mod.config_dirs(bin_dir, args.config_dir)
    seeds = parse_seeds(args.seeds) if args.seeds else []
    jobs = expand_jobs(args.sequences, args.configs, seeds, args.set or [], dirs)
    settings = {"bin_dir": bin_dir, "cache_dir": os.path.abspath(args.cache or os.path.join(sweep, "sequences")),
                "threads": args.threads, "drop_scans": args.drop_scans}
    write_plan(sweep, jobs, settings)
    scenarios = sorted({j["scenario"] for j in jobs})
    print(f"swicp_sweep: planned {len(jobs)} jobs ({len(scenarios)} sequence labels x {len(args.configs)} configs"
          f"{f' x {len(seeds)} seeds' if seeds else ''}) in {layout.jobs_file(sweep)}")
    return 0
