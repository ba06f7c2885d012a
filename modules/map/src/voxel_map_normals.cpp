// Normals and planarity from a PCA of each point's k nearest map neighbours (within normal_radius).
// Eigenvalues λ0 ≤ λ1 ≤ λ2 of the neighbourhood covariance give
//   normal     = eigenvector of λ0, oriented so its largest-magnitude component is positive,
//   planarity  = 1 − λ0 / λ1      (1 on any flat patch, 0 where the normal is undefined: a line, a blob),
//   curvature  = λ0 / (λ0 + λ1 + λ2).
// Too few neighbours, or no distinct plane (planarity below kMinPlanarity), give normal 0, planarity 0.
#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "swicp/map/voxel_map.hpp"

namespace swicp::map {
namespace {

// Below this the smallest two eigenvalues are too close to tell the normal apart from a tangent.
constexpr double kMinPlanarity = 1e-2;

void clearNormal(MapPoint& m) {
  m.normal_x = m.normal_y = m.normal_z = 0.0F;
  m.planarity = 0.0F;
  m.curvature = 0.0F;
}

Eigen::Vector3d orient(Eigen::Vector3d n) {
  Eigen::Index axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  return n[axis] < 0.0 ? Eigen::Vector3d(-n) : n;
}

}  // namespace

std::size_t VoxelMap::recomputeDirtyNormals() {
  std::sort(dirty_.begin(), dirty_.end());
  for (const std::uint32_t index : dirty_) {
    estimateNormal(index, scratch_);
    is_dirty_[index] = 0;
  }
  for (const std::uint32_t index : dirty_) refreshVoxelBound((*cloud_)[index].getVector3fMap());
  const std::size_t count = dirty_.size();
  normals_computed_ += count;
  dirty_.clear();
  return count;
}

void VoxelMap::estimateNormal(std::uint32_t index, std::vector<Candidate>& scratch) {
  MapPoint& m = (*cloud_)[index];
  const Eigen::Vector3f p(m.x, m.y, m.z);
  const std::size_t k = config_.normal_neighbours;
  // Ties are broken by index, so the neighbourhood does not depend on the order voxels are visited.
  nearestK(p, k, static_cast<float>(config_.normal_radius), scratch);
  PointState& state = state_[index];
  state.neighbourhood_sq = scratch.size() == k ? scratch.back().sq_dist
                                               : static_cast<float>(config_.normal_radius * config_.normal_radius);
  if (scratch.size() < config_.min_normal_neighbours) {
    clearNormal(m);
    return;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Candidate& c : scratch) mean += (*cloud_)[c.index].getVector3fMap().cast<double>();
  mean /= static_cast<double>(scratch.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Candidate& c : scratch) {
    const Eigen::Vector3d d = (*cloud_)[c.index].getVector3fMap().cast<double>() - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(scratch.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  const Eigen::Vector3d lambda = solver.eigenvalues().cwiseMax(0.0);
  const double total = lambda.sum();
  const double planarity = lambda[1] > 0.0 ? 1.0 - lambda[0] / lambda[1] : 0.0;
  const Eigen::Vector3d normal = orient(solver.eigenvectors().col(0));
  if (solver.info() != Eigen::Success || !(planarity >= kMinPlanarity) || !normal.allFinite() || !(total > 0.0)) {
    clearNormal(m);
    return;
  }
  m.normal_x = static_cast<float>(normal.x());
  m.normal_y = static_cast<float>(normal.y());
  m.normal_z = static_cast<float>(normal.z());
  m.planarity = static_cast<float>(std::min(planarity, 1.0));
  m.curvature = static_cast<float>(lambda[0] / total);
}

}  // namespace swicp::map
