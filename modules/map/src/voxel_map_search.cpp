// Neighbour queries over the voxel hash (see voxel_walk.hpp for why they are exact and cheap).
#include <algorithm>
#include <array>
#include <cmath>

#include <pcl/kdtree/kdtree_flann.h>

#include "swicp/map/voxel_map.hpp"
#include "voxel_walk.hpp"

namespace swicp::map {

int VoxelMap::nearest(const Eigen::Vector3f& q, float max_dist, float* sq_dist) const {
  if (!q.allFinite() || !std::isfinite(max_dist) || max_dist < 0.0F || voxels_.empty()) return -1;
  // Far outside the storable range nothing can be near, and the voxel index would overflow.
  if (q.cwiseAbs().maxCoeff() > 2.0F * kMaxCoordinate) return -1;
  max_dist = std::min(max_dist, 4.0F * kMaxCoordinate);
  return nearestWithin(q, max_dist * max_dist, sq_dist);
}

int VoxelMap::nearestWithin(const Eigen::Vector3f& q, float max_sq, float* sq_dist) const {
  float best_sq = max_sq;
  int best = -1;
  detail::forVoxelsNear(voxels_, static_cast<float>(config_.voxel_size), inverse_voxel_size_, q, &best_sq,
                        [&](const Voxel& voxel, float /*gap_sq*/) {
                          for (const Entry& e : voxel.entries) {
                            const float dx = e.x - q.x();
                            const float dy = e.y - q.y();
                            const float dz = e.z - q.z();
                            const float d = dx * dx + dy * dy + dz * dz;
                            const int index = static_cast<int>(e.index);
                            if (d < best_sq || (d == best_sq && (best < 0 || index < best))) {
                              best_sq = d;
                              best = index;
                            }
                          }
                        });
  if (best >= 0 && sq_dist != nullptr) *sq_dist = best_sq;
  return best;
}

void VoxelMap::nearestK(const Eigen::Vector3f& q, std::size_t k, float radius, std::vector<Candidate>& out) const {
  out.clear();
  if (k == 0) return;
  const auto closer = [](const Candidate& a, const Candidate& b) {
    return a.sq_dist < b.sq_dist || (a.sq_dist == b.sq_dist && a.index < b.index);
  };
  float bound_sq = radius * radius;
  detail::forVoxelsNear(voxels_, static_cast<float>(config_.voxel_size), inverse_voxel_size_, q, &bound_sq,
                        [&](const Voxel& voxel, float /*gap_sq*/) {
                          for (const Entry& e : voxel.entries) {
                            const float dx = e.x - q.x();
                            const float dy = e.y - q.y();
                            const float dz = e.z - q.z();
                            const Candidate c{dx * dx + dy * dy + dz * dz, e.index};
                            if (c.sq_dist > bound_sq) continue;
                            if (out.size() == k && !closer(c, out.back())) continue;
                            // Sorted insertion: k is small (about 10), a heap would not pay off.
                            out.insert(std::upper_bound(out.begin(), out.end(), c, closer), c);
                            if (out.size() > k) out.pop_back();
                            if (out.size() == k) bound_sq = out.back().sq_dist;
                          }
                        });
}

void VoxelMap::nearestBatch(const std::vector<Eigen::Vector3f, Eigen::aligned_allocator<Eigen::Vector3f>>& queries,
                            float max_dist, std::vector<int>& indices, std::vector<float>& sq_dists) const {
  indices.resize(queries.size());  // every index is written below
  sq_dists.assign(queries.size(), 0.0F);
  nearestBatch(queries.data(), queries.size(), max_dist, indices.data(), sq_dists.data());
}

void VoxelMap::nearestBatch(const Eigen::Vector3f* queries, std::size_t count, float max_dist, int* indices,
                            float* sq_dists) const {
  for (std::size_t i = 0; i < count; ++i) {
    prefetchAhead(i, count, [queries](std::size_t j) { return queries[j]; });
    indices[i] = nearest(queries[i], max_dist, &sq_dists[i]);
  }
}

bool VoxelMap::storable(const Eigen::Vector3f& p) { return p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxCoordinate; }

void VoxelMap::prefetchSlot(const Eigen::Vector3f& q) const {
  if (storable(q)) voxels_.prefetch(keyOf(q));
}

void VoxelMap::prefetchPoints(const Eigen::Vector3f& q) const {
  if (!storable(q)) return;
  if (const Voxel* voxel = voxels_.find(keyOf(q))) __builtin_prefetch(voxel->entries.data());
}

std::shared_ptr<const VoxelMap::KdTree> VoxelMap::kdtree() const {
  const std::lock_guard<std::mutex> lock(kdtree_mutex_);
  if (cloud_->empty()) return nullptr;
  if (kdtree_ && kdtree_revision_ == revision_) return kdtree_;
  updateAllNormals();  // PCL components that want a tree read the normals of any point
  auto snapshot = std::make_shared<Cloud>(*cloud_);
  auto tree = std::make_shared<KdTree>();
  tree->setInputCloud(snapshot);
  kdtree_ = std::move(tree);
  kdtree_revision_ = revision_;
  return kdtree_;
}

}  // namespace swicp::map
