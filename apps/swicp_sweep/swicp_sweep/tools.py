"""Finding the swicp executables and the command that runs this tool again (for workers)."""
import os
import sys

from .errors import SweepError

def default_bin_dir():
    """The folder of the swicp_sweep launcher: <build>/apps in the build tree, bin/ when installed."""
    launcher = os.environ.get("SWICP_SWEEP_LAUNCHER")
    return os.path.dirname(os.path.abspath(launcher)) if launcher else os.getcwd()


def check_bin_dir(bin_dir):
    for name in ("swicp_odometry", "swicp_simulate"):
        path = os.path.join(bin_dir, name)
        if not os.access(path, os.X_OK):
            raise SweepError(f"{path}: not found or not executable (give --bin-dir, the folder of the swicp apps)")
    return os.path.abspath(bin_dir)


def executable(bin_dir, name):
    return os.path.join(bin_dir, name)


def self_command():
    """argv prefix that runs swicp_sweep with this same interpreter, on this or another host of a shared file system."""
    launcher = os.environ.get("SWICP_SWEEP_LAUNCHER")
    if launcher:
        return [sys.executable, os.path.abspath(launcher)]
    package_parent = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    return ["env", f"PYTHONPATH={package_parent}", sys.executable, "-m", "swicp_sweep"]
