"""examples/python/odometry.py runs and prints the KITTI metric of a simulated drive."""
import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR


def test_example_prints_the_kitti_metric(tmp_path):
    script = SOURCE_DIR / "examples" / "python" / "odometry.py"
    assert len(script.read_text().splitlines()) <= 40
    # From another working directory: the shipped config is found on the config search path. The
    # highway drive covers the metric's shortest segment (100 m) in 60 frames.
    result = subprocess.run([sys.executable, str(script), "--scenario", "highway", "--frames", "60"], capture_output=True, text=True,
                            cwd=tmp_path, env=dict(os.environ), timeout=240)
    assert result.returncode == 0, result.stderr
    match = re.search(r"KITTI: ([0-9.]+) % translation, ([0-9.]+) deg/100 m over (\d+) segments", result.stdout)
    assert match, result.stdout
    assert 0 <= float(match.group(1)) < 10 and int(match.group(3)) >= 1
    assert re.search(r"ATE RMSE: [0-9.]+ m", result.stdout)
