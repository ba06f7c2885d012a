#pragma once
// Turning a plain cloud into a point-to-plane target: MapPoint copies and PCA normals.
#include <cstddef>

#include <pcl/point_cloud.h>

#include "swicp/core/point_types.hpp"

namespace swicp::registration {

/// True when the normal is finite and of (roughly) unit length; a zero normal means "none".
bool hasUsableNormal(const MapPoint& p);
std::size_t countUsableNormals(const pcl::PointCloud<MapPoint>& cloud);

/// Sets normal, curvature (λ0/Σλ) and planarity (1 − λ0/λ1) of every point from a PCA over its k
/// nearest neighbours (itself included). Points with fewer than 3 finite neighbours get normal 0.
void estimateNormals(pcl::PointCloud<MapPoint>& cloud, int k = 10, unsigned threads = 1);

/// A MapPoint cloud with the positions (and intensity/label/probability when the type has them) of `in`;
/// normals zero, observations 1.
template <typename PointT>
pcl::PointCloud<MapPoint> toMapCloud(const pcl::PointCloud<PointT>& in) {
  pcl::PointCloud<MapPoint> out;
  out.resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    const PointT& p = in[i];
    MapPoint& m = out[i];
    m.x = p.x, m.y = p.y, m.z = p.z;
    if constexpr (requires { p.intensity; }) m.intensity = p.intensity;
    if constexpr (requires { p.label; }) m.label = p.label;
    if constexpr (requires { p.probability; }) m.probability = p.probability;
    m.observations = 1;
  }
  out.header = in.header;
  out.is_dense = in.is_dense;
  return out;
}

}  // namespace swicp::registration
