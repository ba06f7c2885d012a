"""swicp: semantic-weighted ICP LiDAR odometry from Python (docs/python.md).

The C++ library does the work; this package is a thin layer over the extension module ``_swicp``.
"""
from . import _swicp
from ._swicp import Error, Odometry, pseudo_classes, register
from . import datasets, io, metrics
from .sim import simulate

__all__ = ["Error", "Odometry", "pseudo_classes", "register", "datasets", "io", "metrics", "simulate"]
