"""Simulated sequences are made once per spec and shared by every config's job.

Several workers may want the same sequence at once: an exclusive lock per cache entry makes one of
them simulate while the others wait; the sequence is written to a temporary folder and renamed into
place when complete, so a crashed simulation never leaves a folder that looks finished.
"""
import fcntl
import os
import shutil
import subprocess

from . import specs, tools
from .errors import SweepError

COMPLETE = ".complete"


def ensure_sequence(sequence, cache_dir, bin_dir, log):
    """The folder of the job's sequence, simulating it first when it is not in the cache yet."""
    if sequence["kind"] == "real":
        return sequence["path"]
    os.makedirs(cache_dir, exist_ok=True)
    final = os.path.join(cache_dir, specs.cache_key(sequence))
    with open(final + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if os.path.isfile(os.path.join(final, COMPLETE)):
            log.write(f"swicp_sweep: reusing simulated sequence {final}\n")
            return final
        _simulate(sequence, final, bin_dir, log)
    return final


def _simulate(sequence, final, bin_dir, log):
    tmp = f"{final}.tmp.{os.getpid()}"
    shutil.rmtree(tmp, ignore_errors=True)
    command = [tools.executable(bin_dir, "swicp_simulate")] + specs.simulate_arguments(sequence, tmp)
    log.write("swicp_sweep: simulating: " + " ".join(command) + "\n")
    log.flush()
    result = subprocess.run(command, stdout=log, stderr=subprocess.STDOUT)
    if result.returncode != 0:
        shutil.rmtree(tmp, ignore_errors=True)
        raise SweepError(f"swicp_simulate exited with {result.returncode}", exit_code=1)
    open(os.path.join(tmp, COMPLETE), "w").close()
    shutil.rmtree(final, ignore_errors=True)  # an incomplete leftover of an older crash
    os.rename(tmp, final)
