"""swicp_sweep: plan, run and report multi-run odometry experiments (see docs/sweep.md)."""
