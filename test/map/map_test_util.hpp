#pragma once
// Small scene builders shared by the map tests.
#include <cstdint>
#include <random>

#include <pcl/point_cloud.h>

#include "swicp/core/point_types.hpp"

namespace swicp::map::test {

using Scan = pcl::PointCloud<ScanPoint>;

inline Scan randomCloud(std::size_t count, float half_extent, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-half_extent, half_extent);
  Scan scan;
  for (std::size_t i = 0; i < count; ++i) scan.push_back(ScanPoint(u(rng), u(rng), u(rng)));
  return scan;
}

inline Scan single(float x, float y, float z, std::uint32_t label = 0, float probability = 1.0F) {
  Scan scan;
  scan.push_back(ScanPoint(x, y, z, 0.0F, label, probability));
  return scan;
}

}  // namespace swicp::map::test
