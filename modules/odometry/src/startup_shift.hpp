#pragma once
// Internal: a direction-free first guess for a registration whose velocity is unknown.
//
// The startup search starts ICP from offsets along the sensor's +x, KITTI's direction of travel. A
// LiDAR mounted otherwise (nuScenes' has the car's forward along +y) on a platform already at speed
// is out of their reach: at 1 Hz nuScenes' first registration landed 6 m off. The horizontal shift
// that puts the most of the scan's occupied cells onto the map's (a bird's-eye occupancy correlation
// over the startup reach) finds that motion whatever the mounting, for one cell lookup per scan cell
// and shift.
#include <optional>

#include <Eigen/Geometry>

#include "swicp/core/point_types.hpp"
#include "swicp/odometry/preprocess.hpp"

namespace swicp::odometry {

/// The world-frame horizontal shift (x, y) of `scan` placed at `pose` that puts the most of its occupied
/// cells (cubes of `cell` m) onto cells occupied by `map`, searched on the cell grid within `reach` m
/// along each axis. None when nothing overlaps at any shift.
std::optional<Eigen::Vector2d> bestHorizontalShift(const pcl::PointCloud<MapPoint>& map, const Cloud& scan,
                                                   const Eigen::Isometry3d& pose, double cell, double reach);

}  // namespace swicp::odometry
