"""Sequence folders: SemanticKITTI/KITTI, RELLIS-3D and PCD layouts (detected as swicp_odometry does)."""
import os

from ._swicp import datasets as _native

Frame = _native.Frame


class Dataset(_native.Dataset):
    """A sequence folder. ``len(ds)``, ``ds[i]``, ``for frame in ds``; ``ds.poses`` (poses.txt as
    written), ``ds.lidar_poses``, ``ds.calib``, ``ds.times``; ``ds.to_gt_frame(poses)`` converts
    LiDAR-frame poses to the frame of poses.txt exactly as swicp_odometry does."""

    simulation = None  # swicp.simulate() puts the simulator's summary here


def open(path, ontology=None):  # noqa: A001 - the API the issue asks for: swicp.datasets.open(path)
    """Opens a sequence folder. ``ontology`` ("semantickitti" | "rellis3d") overrides the detection."""
    return Dataset(os.fspath(path), ontology)
