"""Shared fixtures: paths to the command-line tools built from the same tree, small simulated sequences,
and the shared real-data folder (tests using it skip when it is absent, and fail in CI)."""
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("SWICP_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SHARED_DATA = SOURCE_DIR.parent / "shared" / "data"
DEFAULT_CONFIG = SOURCE_DIR / "configs" / "semantickitti" / "default.ini"


def app(name):
    """A swicp command-line tool of this build (ctest sets SWICP_APPS_DIR)."""
    apps = os.environ.get("SWICP_APPS_DIR")
    if not apps:
        pytest.fail("SWICP_APPS_DIR is not set: run the Python tests through ctest")
    path = pathlib.Path(apps) / name
    if not path.exists():
        pytest.fail(f"{path} is missing: build the apps first")
    return str(path)


def run_app(name, *args, check=True):
    return subprocess.run([app(name), *map(str, args)], capture_output=True, text=True, check=check)


def shared(relative):
    """A path in ../shared/data: skipped where the folder is absent, a failure in CI (CI set), where it
    is always present, so that no test passes there because its data went missing."""
    path = SHARED_DATA / relative
    if not path.exists():
        if os.environ.get("CI"):
            pytest.fail(f"CI: {path} missing")
        pytest.skip(f"{path} not available")
    return path


@pytest.fixture(scope="session")
def small_sequence(tmp_path_factory):
    """24 urban frames from a VLP-32 (seed 3): enough for the pipeline to build a map and move."""
    import swicp

    out = tmp_path_factory.mktemp("sim") / "urban"
    return swicp.simulate(out, "urban", frames=24, seed=3, sensor="vlp32")
