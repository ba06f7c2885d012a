#pragma once
// Scan preprocessing before registration: range crop, label-preserving voxel subsampling and
// constant-velocity deskew. All functions are deterministic (output order follows input order).
#include <Eigen/Geometry>
#include <pcl/point_cloud.h>

#include "swicp/core/point_types.hpp"

namespace swicp::odometry {

using Cloud = pcl::PointCloud<swicp::ScanPoint>;

/// Keeps finite points whose range lies in [min_range, max_range]; labels, probabilities and times travel along.
Cloud cropRange(const Cloud& scan, double min_range, double max_range);

/// One point per voxel of edge `voxel_size`: the first point of the scan that falls in the voxel
/// (as KISS-ICP does). Keeping a real return rather than a centroid keeps its label and probability
/// exact — an average of a car and a road point would carry neither label honestly.
Cloud voxelDownsample(const Cloud& scan, double voxel_size);

/// voxelDownsample(cropRange(scan, min_range, max_range), voxel_size) in one pass, without the
/// full-size intermediate cloud (whose allocation and page faults cost more than the crop itself).
Cloud cropAndDownsample(const Cloud& scan, double min_range, double max_range, double voxel_size);

/// Raises every point's elevation angle by `degrees` about the sensor origin (range and azimuth kept):
/// the re-tilt that undoes a spinning LiDAR's common elevation bias, which bends a flat road into a
/// shallow bowl. Points on the vertical axis are left as they are (their azimuth is undefined).
void correctVerticalAngle(Cloud& scan, double degrees);

/// True when the points carry distinct per-point times (a deskew makes sense).
bool hasPointTimes(const Cloud& scan);

/// Motion compensation under constant velocity: `frame_motion` is the sensor motion over one frame
/// period (pose_{t-1}^-1 * pose_t), `period` its duration in seconds. A point stamped `time` seconds
/// after the sweep start is moved into the sensor frame at `reference_time` by the fraction
/// (time - reference_time) / period of the motion (rotation by slerp on the axis-angle, translation
/// linearly).
Cloud deskew(const Cloud& scan, const Eigen::Isometry3d& frame_motion, double period, double reference_time);

}  // namespace swicp::odometry
