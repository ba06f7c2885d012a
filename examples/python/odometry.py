"""Simulate a short drive, run swicp odometry on it frame by frame and print the KITTI metric.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/odometry.py --scenario highway --frames 60
"""
import argparse
import tempfile

import swicp

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--frames", type=int, default=200, help="scans at 10 Hz (the metric needs >= 100 m)")
parser.add_argument("--scenario", default="urban", help="urban | urban-dynamic | highway | offroad")
parser.add_argument("--seed", type=int, default=3)
parser.add_argument("--config", default="configs/semantickitti/default.ini")
args = parser.parse_args()

with tempfile.TemporaryDirectory() as folder:
    sequence = swicp.simulate(folder, args.scenario, frames=args.frames, seed=args.seed, sensor="vlp32")
    odometry = swicp.Odometry(args.config, ontology=sequence.ontology, initial_pose=sequence.lidar_poses[0])
    for frame in sequence:
        odometry.register_frame(frame.points, frame.labels, frame.probs, frame.times, stamp=frame.stamp)
        if odometry.last_frame["fallback"]:
            print(f"frame {frame.index}: fallback ({odometry.last_frame['fallback_reason']})")

    estimate = sequence.to_gt_frame(odometry.poses)  # the frame of poses.txt, as swicp_odometry writes
    kitti = swicp.metrics.kitti(sequence.poses, estimate)
    ate = swicp.metrics.ate(sequence.poses, estimate)
    print(f"{len(sequence)} frames, {sequence.simulation['path_length_m']:.0f} m")
    if kitti["has_segments"]:
        print(f"KITTI: {kitti['translation_percent']:.3f} % translation, "
              f"{kitti['rotation_deg_per_100m']:.4f} deg/100 m over {kitti['segment_count']} segments")
    else:
        print("KITTI: no segment of 100 m or more (drive longer: --frames)")
    print(f"ATE RMSE: {ate['position_m']['rmse']:.3f} m")
