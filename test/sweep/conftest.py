"""Shared fixtures: the swicp_sweep launcher of the build tree, and a simulation cache shared by the tests."""
import json
import os
import subprocess
import sys

import pytest

SOURCE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(SOURCE, "..", "..", "apps", "swicp_sweep"))


@pytest.fixture(scope="session")
def bin_dir():
    folder = os.environ.get("SWICP_SWEEP_BIN_DIR")
    if not folder or not os.path.isfile(os.path.join(folder, "swicp_sweep")):
        pytest.fail("SWICP_SWEEP_BIN_DIR must name <build>/apps with swicp_sweep (run through ctest)")
    return folder


@pytest.fixture(scope="session")
def shared_cache(tmp_path_factory):
    """Simulated sequences reused by every test of a session (a cache is what a real sweep shares too)."""
    return str(tmp_path_factory.mktemp("sim-cache"))


@pytest.fixture
def sweep_tool(bin_dir):
    """Runs `swicp_sweep ARGS...`; returns the CompletedProcess (text output)."""
    def run(*args, check=True):
        result = subprocess.run([os.path.join(bin_dir, "swicp_sweep")] + [str(a) for a in args],
                                capture_output=True, text=True, timeout=240)
        if check and result.returncode != 0:
            raise AssertionError(f"swicp_sweep {' '.join(map(str, args))} exited {result.returncode}:\n"
                                 f"{result.stdout}\n{result.stderr}")
        return result
    return run


def read_jobs(sweep):
    with open(os.path.join(sweep, "jobs.jsonl")) as f:
        return [json.loads(line) for line in f if line.strip()]
