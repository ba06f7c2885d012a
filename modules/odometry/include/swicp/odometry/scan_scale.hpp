#pragma once
// The `auto` sizes: voxel sizes and the initial correspondence distance chosen from the first usable
// scan, so that one configuration serves a 100 m car LiDAR and a hand-held scanner in a courtyard.
//
// Rule (numbers and measurements in docs/config.md):
//   s = min(1, p90 range / auto_reference_range)        scene scale of the cropped scan
//   registration voxel = 1.5 m · s, map voxel = 0.8 m · s, initial threshold = 2 m · s
//   then both voxels shrink by √2 steps (to 5 cm at least) until the registration subset keeps
//   auto_min_points points.
// A car scan (p90 ≥ 20 m, ≥ 1,400 points left at 1.5 m on every car LiDAR measured) keeps the
// car-tuned 0.8 / 1.5 / 2 m; the hand-held Livox keyframes of ../shared/data (p90 27 m, but only 4-5k
// points) shrink to 0.2 / 0.375 m.
#include <cstddef>

#include "swicp/odometry/config.hpp"
#include "swicp/odometry/preprocess.hpp"

namespace swicp::odometry {

struct ScanScale {
  double map_voxel = 0.8;               // m
  double registration_voxel = 1.5;      // m
  double initial_threshold = 2.0;       // m
  double range_p90 = 0.0;               // m, of the cropped scan (0: no usable point)
  std::size_t registration_points = 0;  // size of the registration subset with these voxels
};

/// The car-tuned sizes that `auto` scales (m).
inline constexpr double kCarMapVoxel = 0.8;
inline constexpr double kCarRegistrationVoxel = 1.5;
inline constexpr double kCarInitialThreshold = 2.0;

/// Resolves every `auto` size of `settings` from `scan` (explicit values are kept as given).
ScanScale chooseScanScale(const Cloud& scan, const OdometrySettings& settings);

}  // namespace swicp::odometry
