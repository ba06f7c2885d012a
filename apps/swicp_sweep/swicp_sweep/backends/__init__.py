"""Backends run `swicp_sweep run-job SWEEP ID` for a list of job ids; markers tell the outcome."""
from . import local, parallel, slurm

BACKENDS = {"local": local.run, "parallel": parallel.run, "slurm": slurm.run}
