// PCA normals for plain target clouds (a VoxelMap computes its own).
#include "swicp/registration/target_normals.hpp"

#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <pcl/search/kdtree.h>

#include "parallel.hpp"

namespace swicp::registration {

bool hasUsableNormal(const MapPoint& p) {
  const float sq = p.normal_x * p.normal_x + p.normal_y * p.normal_y + p.normal_z * p.normal_z;
  return std::isfinite(sq) && sq > 0.25F;
}

std::size_t countUsableNormals(const pcl::PointCloud<MapPoint>& cloud) {
  std::size_t count = 0;
  for (const MapPoint& p : cloud) count += hasUsableNormal(p) ? 1U : 0U;
  return count;
}

namespace {

void clearNormal(MapPoint& p) {
  p.normal_x = p.normal_y = p.normal_z = 0.0F;
  p.curvature = 0.0F;
  p.planarity = 0.0F;
}

void fitNormal(MapPoint& p, const pcl::PointCloud<MapPoint>& cloud, const pcl::Indices& neighbours) {
  if (neighbours.size() < 3) return clearNormal(p);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto i : neighbours) mean += cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
  mean /= static_cast<double>(neighbours.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto i : neighbours) {
    const Eigen::Vector3d d = cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  const Eigen::Vector3d ev = eig.eigenvalues().cwiseMax(0.0);
  const Eigen::Vector3d n = eig.eigenvectors().col(0);
  const double total = ev.sum();
  if (!(total > 0.0) || !n.allFinite()) return clearNormal(p);
  p.normal_x = static_cast<float>(n.x()), p.normal_y = static_cast<float>(n.y()),
  p.normal_z = static_cast<float>(n.z());
  p.curvature = static_cast<float>(ev(0) / total);
  p.planarity = ev(1) > 0.0 ? static_cast<float>(1.0 - ev(0) / ev(1)) : 0.0F;
}

}  // namespace

void estimateNormals(pcl::PointCloud<MapPoint>& cloud, int k, unsigned threads) {
  if (cloud.empty()) return;
  const pcl::PointCloud<MapPoint>::Ptr positions(new pcl::PointCloud<MapPoint>(cloud));
  pcl::search::KdTree<MapPoint> tree;
  tree.setInputCloud(positions);
  detail::parallelChunks(cloud.size(), detail::resolveThreads(threads), [&](std::size_t begin, std::size_t end) {
    pcl::Indices neighbours;
    std::vector<float> sq;
    for (std::size_t i = begin; i < end; ++i) {
      const MapPoint& q = (*positions)[i];
      if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
        clearNormal(cloud[i]);
        continue;
      }
      tree.nearestKSearch(q, k, neighbours, sq);
      fitNormal(cloud[i], *positions, neighbours);
    }
  });
}

}  // namespace swicp::registration
