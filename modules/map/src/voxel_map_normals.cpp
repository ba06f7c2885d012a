// Normals and planarity from a PCA of each point's k nearest map neighbours (within normal_radius).
// Eigenvalues λ0 ≤ λ1 ≤ λ2 of the neighbourhood covariance give
//   normal     = eigenvector of λ0, oriented so its largest-magnitude component is positive,
//   planarity  = 1 − λ0 / λ1      (1 on any flat patch, 0 where the normal is undefined: a line, a blob),
//   curvature  = λ0 / (λ0 + λ1 + λ2).
// Too few neighbours, or no distinct plane (planarity below kMinPlanarity), give normal 0, planarity 0.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <thread>
#include <vector>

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

/// Interleaves the low 21 bits of the three voxel coordinates (offset to be non-negative).
std::uint64_t mortonCode(const VoxelKey& k) {
  const auto spread = [](std::int32_t v) {
    std::uint64_t x = static_cast<std::uint64_t>(static_cast<std::uint32_t>(v) + (1U << 20U)) & 0x1fffffULL;
    x = (x | (x << 32U)) & 0x1f00000000ffffULL;
    x = (x | (x << 16U)) & 0x1f0000ff0000ffULL;
    x = (x | (x << 8U)) & 0x100f00f00f00f00fULL;
    x = (x | (x << 4U)) & 0x10c30c30c30c30c3ULL;
    x = (x | (x << 2U)) & 0x1249249249249249ULL;
    return x;
  };
  return spread(k.x) | (spread(k.y) << 1U) | (spread(k.z) << 2U);
}

Eigen::Vector3d orient(Eigen::Vector3d n) {
  Eigen::Index axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  return n[axis] < 0.0 ? Eigen::Vector3d(-n) : n;
}

/// The dirty points among index_at(0 .. count-1) (out-of-range indices skipped), taken off `is_dirty`;
/// clearing the flag as a point is taken also makes a repeated index count once.
template <typename IndexAt>
std::vector<std::uint32_t> takeStale(std::vector<std::uint8_t>& is_dirty, std::size_t count, IndexAt index_at) {
  std::vector<std::uint32_t> stale;
  for (std::size_t i = 0; i < count; ++i) {
    const std::int64_t index = index_at(i);
    if (index < 0 || static_cast<std::size_t>(index) >= is_dirty.size() || is_dirty[index] == 0) continue;
    is_dirty[index] = 0;
    stale.push_back(static_cast<std::uint32_t>(index));
  }
  return stale;
}

}  // namespace

std::size_t VoxelMap::updateNormals(const int* indices, std::size_t count) const {
  const std::lock_guard<std::mutex> lock(normals_mutex_);
  std::vector<std::uint32_t> stale = takeStale(is_dirty_, count, [indices](std::size_t i) { return indices[i]; });
  return estimateNormals(stale);
}

std::size_t VoxelMap::updateAllNormals() const {
  const std::lock_guard<std::mutex> lock(normals_mutex_);
  std::vector<std::uint32_t> stale =
      takeStale(is_dirty_, is_dirty_.size(), [](std::size_t i) { return static_cast<std::int64_t>(i); });
  return estimateNormals(stale);
}

std::uint64_t VoxelMap::normalsComputed() const {
  const std::lock_guard<std::mutex> lock(normals_mutex_);
  return normals_computed_;
}

std::size_t VoxelMap::updateEagerly() {
  if (config_.lazy_normals) return 0;
  const std::size_t count = updateAllNormals();
  refreshEstimatedBounds();
  return count;
}

void VoxelMap::refreshEstimatedBounds() {
  const std::lock_guard<std::mutex> lock(normals_mutex_);
  for (const std::uint32_t index : estimated_) refreshVoxelBound((*cloud_)[index].getVector3fMap());
  estimated_.clear();
}

std::size_t VoxelMap::estimateNormals(std::vector<std::uint32_t>& indices) const {
  // Spatial (Morton) order: consecutive estimates then share voxels in cache, which matters more than
  // arithmetic here. The order does not change any result.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order;
  order.reserve(indices.size());
  for (const std::uint32_t index : indices)
    order.emplace_back(mortonCode(keyOf((*cloud_)[index].getVector3fMap())), index);
  std::sort(order.begin(), order.end());
  for (std::size_t i = 0; i < order.size(); ++i) indices[i] = order[i].second;
  // Each estimate reads positions and writes only its own point, so any split gives the same result.
  // Plain threads over contiguous chunks: a join sleeps, whereas OpenMP's spinning barrier doubled the
  // wall time on a loaded machine (see docs/performance.md, Registration).
  const auto work = [this, &indices](std::size_t begin, std::size_t end) {
    std::vector<Candidate> scratch;
    const auto position_of = [this, &indices, begin](std::size_t j) {
      return (*cloud_)[indices[begin + j]].getVector3fMap();
    };
    for (std::size_t i = begin; i < end; ++i) {
      prefetchAhead(i - begin, end - begin, position_of);
      estimateNormal(indices[i], scratch);
    }
  };
  const std::size_t chunks = indices.size() >= 1024 ? threads_ : 1;
  const std::size_t per_chunk = (indices.size() + chunks - 1) / chunks;
  std::vector<std::thread> helpers;
  for (std::size_t c = 1; c < chunks; ++c) {
    helpers.emplace_back(work, std::min(indices.size(), c * per_chunk), std::min(indices.size(), (c + 1) * per_chunk));
  }
  work(0, std::min(indices.size(), per_chunk));
  for (auto& t : helpers) t.join();
  estimated_.insert(estimated_.end(), indices.begin(), indices.end());
  normals_computed_ += indices.size();
  return indices.size();
}

void VoxelMap::estimateNormal(std::uint32_t index, std::vector<Candidate>& scratch) const {
  MapPoint& m = (*cloud_)[index];
  const Eigen::Vector3f p(m.x, m.y, m.z);
  const std::size_t k = config_.normal_neighbours;
  const auto radius = static_cast<float>(config_.normal_radius);
  PointState& state = state_[index];
  // Search a smaller ball first: if it already holds k points they are the k nearest overall, and it
  // prunes most voxels. Points usually gain neighbours, so the previous k-th distance (with slack) is
  // a good guess when there was one. Otherwise search the full radius.
  const float guess = state.neighbourhood_sq < radius * radius ? 1.2F * std::sqrt(state.neighbourhood_sq) : radius;
  if (guess < radius) nearestK(p, k, guess, scratch);
  // Ties are broken by index, so the neighbourhood does not depend on the order voxels are visited.
  if (guess >= radius || scratch.size() < k) nearestK(p, k, radius, scratch);
  state.neighbourhood_sq = scratch.size() == k ? scratch.back().sq_dist : radius * radius;
  state.changes = 0;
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
  // The closed-form 3x3 solver is several times faster than the iterative one and, in double, accurate
  // to far better than the float normal it produces (the plane and cylinder tests check this).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov);
  const Eigen::Vector3d lambda = solver.eigenvalues().cwiseMax(0.0);
  const double total = lambda.sum();
  // The direct solver resolves eigenvalues to ~1e-9 of λ2, so λ1 below 1e-6 λ2 means collinear
  // neighbours (a 1000:1 patch): no plane, whatever the noise in λ0/λ1 says.
  const double planarity = lambda[1] > 1e-6 * lambda[2] ? 1.0 - lambda[0] / lambda[1] : 0.0;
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
