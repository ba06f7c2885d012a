// Cropping: one pass over the voxels decides what lies beyond the radius, then the cloud is compacted
// by moving points from its end into the holes, which costs O(removed), not O(size).
#include <algorithm>

#include "swicp/map/voxel_map.hpp"

namespace swicp::map {
namespace {

/// Squared distances from c to the nearest and the farthest point of the voxel box.
void boxDistances(const VoxelKey& k, float voxel_size, const Eigen::Vector3f& c, float& near_sq, float& far_sq) {
  const Eigen::Vector3f lo(static_cast<float>(k.x) * voxel_size, static_cast<float>(k.y) * voxel_size,
                           static_cast<float>(k.z) * voxel_size);
  const Eigen::Vector3f hi = lo + Eigen::Vector3f::Constant(voxel_size);
  near_sq = 0.0F;
  far_sq = 0.0F;
  for (int a = 0; a < 3; ++a) {
    const float gap = std::max({0.0F, lo[a] - c[a], c[a] - hi[a]});
    const float span = std::max(std::abs(c[a] - lo[a]), std::abs(c[a] - hi[a]));
    near_sq += gap * gap;
    far_sq += span * span;
  }
}

}  // namespace

std::size_t VoxelMap::removeFarFrom(const Eigen::Vector3d& center) {
  const Eigen::Vector3f c = center.cast<float>();
  if (!c.allFinite()) return 0;
  bumpRevision();  // first, as in insert()
  refreshEstimatedBounds();
  std::vector<std::uint32_t> removed = detachFarPoints(c, static_cast<float>(config_.max_radius));
  if (removed.empty()) return 0;
  // The remaining points that had a removed point among their neighbours need a new normal.
  for (const std::uint32_t index : removed) {
    const MapPoint& m = (*cloud_)[index];
    markNeighbourhoodChanged(Eigen::Vector3f(m.x, m.y, m.z));
  }
  std::sort(removed.begin(), removed.end());
  compact(removed);
  updateEagerly();
  return removed.size();
}

std::vector<std::uint32_t> VoxelMap::detachFarPoints(const Eigen::Vector3f& center, float radius) {
  const float radius_sq = radius * radius;
  const auto voxel_size = static_cast<float>(config_.voxel_size);
  std::vector<std::uint32_t> removed;
  std::vector<VoxelKey> emptied;
  for (auto& item : voxels_) {
    const VoxelKey& key = item.first;  // a key changed in place would be lost to its hash slot
    Voxel& voxel = item.second;
    float near_sq = 0.0F;
    float far_sq = 0.0F;
    boxDistances(key, voxel_size, center, near_sq, far_sq);
    if (far_sq <= radius_sq) continue;  // entirely inside
    auto& entries = voxel.entries;
    const auto beyond = [&](const Entry& e) {
      return (Eigen::Vector3f(e.x, e.y, e.z) - center).squaredNorm() > radius_sq;
    };
    for (const Entry& e : entries) {
      if (near_sq > radius_sq || beyond(e)) removed.push_back(e.index);
    }
    if (near_sq > radius_sq)
      entries.clear();
    else
      entries.erase(std::remove_if(entries.begin(), entries.end(), beyond), entries.end());
    if (entries.empty()) emptied.push_back(key);
  }
  // Erasing shifts slots, so it waits until the walk is done.
  for (const VoxelKey& key : emptied) voxels_.erase(key);
  return removed;
}

void VoxelMap::compact(const std::vector<std::uint32_t>& sorted_removed) {
  const std::size_t n = cloud_->size();
  std::vector<std::uint8_t> is_removed(n, 0);
  for (const std::uint32_t index : sorted_removed) is_removed[index] = 1;
  std::size_t tail = n;  // [tail, n) holds only points already moved or removed
  for (const std::uint32_t hole : sorted_removed) {
    if (hole >= tail) break;
    do {
      --tail;
    } while (tail > hole && is_removed[tail] != 0);
    if (tail == hole) break;
    movePoint(static_cast<std::uint32_t>(tail), hole);
  }
  const std::size_t kept = n - sorted_removed.size();
  cloud_->resize(kept);
  state_.resize(kept);
  is_dirty_.resize(kept);
}

void VoxelMap::movePoint(std::uint32_t from, std::uint32_t to) {
  const MapPoint& m = (*cloud_)[from];
  auto& entries = voxels_.at(keyOf(Eigen::Vector3f(m.x, m.y, m.z))).entries;
  for (Entry& e : entries) {
    if (e.index == from) e.index = to;
  }
  (*cloud_)[to] = m;
  state_[to] = state_[from];
  is_dirty_[to] = is_dirty_[from];
}

}  // namespace swicp::map
