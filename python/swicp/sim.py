"""The built-in synthetic sequences (docs/simulator.md)."""
import os

from . import _swicp, datasets


def simulate(out, scenario="urban", frames=100, seed=1, *, sensor="", labels="predicted", skew=False,
             point_times=True, ideal_sensor=False, trajectory="", confusion=""):
    """Writes a simulated sequence to ``out`` (as swicp_simulate) and returns it opened as a
    :class:`swicp.datasets.Dataset`; the simulator's summary is in ``.simulation``. ``point_times=False``
    (with ``skew=True``) is ``--no-point-times``: distorted scans without ``point_times/``."""
    summary = _swicp._simulate(os.fspath(out), scenario, frames, seed, sensor, labels, skew, point_times,
                               ideal_sensor, os.fspath(trajectory), os.fspath(confusion))
    dataset = datasets.open(out)
    dataset.simulation = summary
    return dataset
