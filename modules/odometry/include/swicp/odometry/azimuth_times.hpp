#pragma once
// Per-point firing times for spinning-LiDAR scans written without them (RELLIS-3D's .bin files, many
// bag exports), so that the constant-velocity deskew can still undo the motion during the sweep.
#include "swicp/odometry/preprocess.hpp"

namespace swicp::odometry {

/// Stamps every point with the time a spinning LiDAR fired it, from its azimuth: `sweep` seconds per
/// revolution, turning the way the file's point order turns, from the azimuth where the sweep starts.
/// Both layouts of real files work: column-major (every beam of a column, then the next: Ouster, as
/// RELLIS-3D writes) and ring-major (ring by ring: Velodyne, KITTI), whose first ring may have no return
/// at the start. Returns near the start azimuth are told apart as the sweep's first or last by the
/// file order (docs/config.md, `odometry.azimuth_times`).
void assignAzimuthTimes(Cloud& scan, double sweep);

}  // namespace swicp::odometry
