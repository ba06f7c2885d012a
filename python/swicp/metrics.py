"""KITTI odometry metric, RPE and ATE on numpy pose arrays (N×4×4, N×3×4 or N×12), computed by the
same code as swicp_eval (docs/metrics.md)."""
from ._swicp.metrics import ate, evaluate, kitti, rpe

__all__ = ["kitti", "rpe", "ate", "evaluate"]
