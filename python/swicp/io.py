"""KITTI pose files, read and written by the library's own reader/writer."""
from ._swicp.io import read_kitti_poses, write_kitti_poses

__all__ = ["read_kitti_poses", "write_kitti_poses"]
