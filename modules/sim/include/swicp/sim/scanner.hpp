#pragma once
// One sweep of the sensor through the scene: rays fired column by column while the ego moves (with
// --skew each column uses the pose at its firing time and points stay in that instantaneous sensor
// frame, as a real spinning LiDAR delivers them), range noise, dropouts, outliers, intensities.
#include <cstdint>
#include <vector>

#include <pcl/point_cloud.h>

#include "swicp/core/point_types.hpp"
#include "swicp/sim/scene.hpp"

namespace swicp::sim {

struct SimulatedScan {
  pcl::PointCloud<swicp::ScanPoint> cloud;  // label = ground-truth label word, probability 1, time
  std::vector<Eigen::Vector3f> world;       // each point in the world frame (zeros for no-returns)
  std::vector<std::uint8_t> returned;       // 0 for the (0,0,0) no-return points of organised sensors
};

/// Sweep `frame` of the scene; skew = fire columns over the sweep period while the ego moves.
SimulatedScan simulateScan(const Scene& scene, std::size_t frame, bool skew);

}  // namespace swicp::sim
