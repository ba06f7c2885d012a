"""Simulated sequences are made once per spec and shared by every config's job.

Several workers may want the same sequence at once: an exclusive lock per cache entry makes one of
them simulate while the others wait; the sequence is written to a temporary folder and renamed into
place when complete, so a crashed simulation never leaves a folder that looks finished.

A cached sequence records which swicp_simulate made it (the executable's sha1 in its completion marker):
after the simulator is rebuilt with other code, the same spec can describe another world (the recorded
drives' worlds changed so on 2026-12-17), so a sequence made by another build is simulated again.
"""
import fcntl
import hashlib
import os
import shutil
import subprocess

from . import specs, tools
from .errors import SweepError

COMPLETE = ".complete"
# Written instead of COMPLETE when the scans were dropped (--drop-scans): the folder keeps its small text
# files (poses.txt for the report's trajectory plots), and a job that needs the scans again re-simulates.
SCANS_DROPPED = ".scans_dropped"


def ensure_sequence(sequence, cache_dir, bin_dir, log):
    """The folder of the job's sequence, simulating it first when it is not in the cache yet."""
    if sequence["kind"] == "real":
        return sequence["path"]
    os.makedirs(cache_dir, exist_ok=True)
    final = os.path.join(cache_dir, specs.cache_key(sequence))
    simulator = simulator_digest(bin_dir)
    with open(final + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        marker = os.path.join(final, COMPLETE)
        if os.path.isfile(marker):
            with open(marker) as f:
                made_by = f.read().strip()
            if made_by == simulator:
                log.write(f"swicp_sweep: reusing simulated sequence {final}\n")
                return final
            log.write(f"swicp_sweep: {final} was made by another swicp_simulate build; simulating it again\n")
        _simulate(sequence, final, bin_dir, simulator, log)
    return final


def simulator_digest(bin_dir):
    """sha1 of the swicp_simulate executable that makes the sequences."""
    with open(tools.executable(bin_dir, "swicp_simulate"), "rb") as f:
        return hashlib.sha1(f.read()).hexdigest()


def _simulate(sequence, final, bin_dir, simulator, log):
    tmp = f"{final}.tmp.{os.getpid()}"
    shutil.rmtree(tmp, ignore_errors=True)
    command = [tools.executable(bin_dir, "swicp_simulate")] + specs.simulate_arguments(sequence, tmp)
    log.write("swicp_sweep: simulating: " + " ".join(command) + "\n")
    log.flush()
    result = subprocess.run(command, stdout=log, stderr=subprocess.STDOUT)
    if result.returncode != 0:
        shutil.rmtree(tmp, ignore_errors=True)
        raise SweepError(f"swicp_simulate exited with {result.returncode}", exit_code=1)
    with open(os.path.join(tmp, COMPLETE), "w") as f:
        f.write(simulator + "\n")
    shutil.rmtree(final, ignore_errors=True)  # an incomplete leftover of an older crash
    os.rename(tmp, final)


def drop_scans_when_unused(sweep, plan, job, jobs, is_done):
    """With the plan's drop_scans: deletes the scans of the job's simulated sequence once every job of the
    plan that uses the sequence is done. Keeps the folder's files (poses, times, calibration)."""
    if not plan.get("drop_scans") or job["sequence"]["kind"] == "real":
        return
    key = specs.cache_key(job["sequence"])
    final = os.path.join(plan["cache_dir"], key)
    with open(final + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        users = [j for j in jobs if j["sequence"]["kind"] == "sim" and specs.cache_key(j["sequence"]) == key]
        if not os.path.isfile(os.path.join(final, COMPLETE)) or not all(is_done(j) for j in users):
            return
        os.unlink(os.path.join(final, COMPLETE))
        for entry in os.scandir(final):
            if entry.is_dir(follow_symlinks=False):
                shutil.rmtree(entry.path)
        with open(os.path.join(final, SCANS_DROPPED), "w") as f:
            f.write(f"scans deleted after the last of {len(users)} jobs finished (--drop-scans)\n")
