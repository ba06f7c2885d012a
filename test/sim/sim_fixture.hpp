#pragma once
// Shared helpers for the simulator tests: small scenes, world-frame point sets, point-to-plane residuals.
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <pcl/kdtree/kdtree_flann.h>

#include "swicp/core/label_map.hpp"
#include "swicp/sim/simulator.hpp"

namespace swicp::sim::test {

inline SimOptions smallOptions(const std::string& scenario, const std::string& sensor, std::size_t frames,
                               std::uint64_t seed = 3) {
  SimOptions o;
  o.scenario = scenario;
  o.sensor = sensor;
  o.frames = frames;
  o.seed = seed;
  o.predicted_labels = false;
  return o;
}

/// Points (world frame, via `pose`) of a scan whose class passes `keep`.
template <typename Keep>
pcl::PointCloud<ScanPoint>::Ptr worldPoints(const SimulatedScan& scan, const Eigen::Isometry3d& pose, Keep keep) {
  auto out = pcl::PointCloud<ScanPoint>::Ptr(new pcl::PointCloud<ScanPoint>);
  const Eigen::Isometry3f p = pose.cast<float>();
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    if (scan.returned[i] == 0 || !keep(semanticId(scan.cloud[i].label))) continue;
    ScanPoint q = scan.cloud[i];
    q.getVector3fMap() = p * q.getVector3fMap();
    out->push_back(q);
  }
  return out;
}

/// |distance| of each query point to the plane through its 10 nearest reference points (skipped when
/// the neighbourhood is wider than 1 m or not planar).
inline std::vector<double> pointToPlane(const pcl::PointCloud<ScanPoint>::Ptr& reference,
                                        const pcl::PointCloud<ScanPoint>& queries, std::size_t stride = 7) {
  pcl::KdTreeFLANN<ScanPoint> tree;
  tree.setInputCloud(reference);
  std::vector<double> residuals;
  std::vector<int> idx;
  std::vector<float> d2;
  for (std::size_t i = 0; i < queries.size(); i += stride) {
    if (tree.nearestKSearch(queries[i], 10, idx, d2) < 10 || d2.back() > 1.0F) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int k : idx) mean += (*reference)[static_cast<std::size_t>(k)].getVector3fMap().cast<double>();
    mean /= 10.0;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int k : idx) {
      const Eigen::Vector3d v = (*reference)[static_cast<std::size_t>(k)].getVector3fMap().cast<double>() - mean;
      cov += v * v.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    if (es.eigenvalues()(0) > 0.3 * es.eigenvalues()(1)) continue;  // not a plane
    residuals.push_back(std::fabs(es.eigenvectors().col(0).dot(queries[i].getVector3fMap().cast<double>() - mean)));
  }
  return residuals;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 1e9;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace swicp::sim::test
