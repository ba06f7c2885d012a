// Neighbour queries over the voxel hash. A point within distance d of q lies in a voxel whose index
// differs from q's by at most ceil(d / voxel_size) per axis, so searching that block of voxels is
// exact; voxels whose box is farther than the best distance so far are skipped before the hash
// lookup, which is what makes the common case (a close match in q's own voxel) cheap.
#include <algorithm>
#include <array>
#include <cmath>

#include <pcl/kdtree/kdtree_flann.h>

#include "swicp/map/voxel_map.hpp"

namespace swicp::map {
namespace {

using Offset = std::array<int, 3>;

std::vector<Offset> makeOffsets(int ring) {
  std::vector<Offset> offsets;
  for (int x = -ring; x <= ring; ++x) {
    for (int y = -ring; y <= ring; ++y) {
      for (int z = -ring; z <= ring; ++z) offsets.push_back({x, y, z});
    }
  }
  // Closest voxels first, so that the pruning bound tightens early.
  std::stable_sort(offsets.begin(), offsets.end(), [](const Offset& a, const Offset& b) {
    return a[0] * a[0] + a[1] * a[1] + a[2] * a[2] < b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
  });
  return offsets;
}

constexpr int kCachedRings = 4;

const std::vector<Offset>& cachedOffsets(int ring) {
  static const std::array<std::vector<Offset>, kCachedRings + 1> cache = [] {
    std::array<std::vector<Offset>, kCachedRings + 1> c;
    for (int r = 0; r <= kCachedRings; ++r) c[static_cast<std::size_t>(r)] = makeOffsets(r);
    return c;
  }();
  return cache[static_cast<std::size_t>(ring)];
}

/// Squared distance from q to the box of voxel k.
float boxGapSq(const VoxelKey& k, float voxel_size, const Eigen::Vector3f& q) {
  const std::array<float, 3> lo{static_cast<float>(k.x) * voxel_size, static_cast<float>(k.y) * voxel_size,
                                static_cast<float>(k.z) * voxel_size};
  float sum = 0.0F;
  for (int a = 0; a < 3; ++a) {
    const float gap = std::max({0.0F, lo[static_cast<std::size_t>(a)] - q[a], q[a] - (lo[static_cast<std::size_t>(a)] + voxel_size)});
    sum += gap * gap;
  }
  return sum;
}

/// Calls visit(key, voxel) for every voxel that may hold a point within sqrt(*bound_sq) of q; *bound_sq
/// may shrink during the walk (nearest search). Falls back to scanning the table when the block of
/// voxels would be larger than the table.
template <typename Table, typename Visit>
void forVoxelsNear(const Table& table, const VoxelKey& center, float voxel_size, const Eigen::Vector3f& q,
                   const float* bound_sq, Visit&& visit) {
  const float radius = std::sqrt(*bound_sq);
  const double ring_d = std::ceil(static_cast<double>(radius) / static_cast<double>(voxel_size));
  const double block = (2.0 * ring_d + 1.0) * (2.0 * ring_d + 1.0) * (2.0 * ring_d + 1.0);
  if (block > static_cast<double>(table.size())) {
    for (const auto& item : table) {
      if (boxGapSq(item.first, voxel_size, q) <= *bound_sq) visit(item.second);
    }
    return;
  }
  const int ring = static_cast<int>(ring_d);
  std::vector<Offset> uncached;
  if (ring > kCachedRings) uncached = makeOffsets(ring);
  const std::vector<Offset>& offsets = ring > kCachedRings ? uncached : cachedOffsets(ring);
  for (const Offset& o : offsets) {
    const VoxelKey k{center.x + o[0], center.y + o[1], center.z + o[2]};
    if (boxGapSq(k, voxel_size, q) > *bound_sq) continue;
    const auto it = table.find(k);
    if (it != table.end()) visit(it->second);
  }
}

}  // namespace

int VoxelMap::nearest(const Eigen::Vector3f& q, float max_dist, float* sq_dist) const {
  if (!q.allFinite() || !std::isfinite(max_dist) || max_dist < 0.0F || voxels_.empty()) return -1;
  return nearestWithin(q, max_dist * max_dist, sq_dist);
}

int VoxelMap::nearestWithin(const Eigen::Vector3f& q, float max_sq, float* sq_dist) const {
  float best_sq = max_sq;
  int best = -1;
  forVoxelsNear(voxels_, keyOf(q), static_cast<float>(config_.voxel_size), q, &best_sq, [&](const Voxel& voxel) {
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

void VoxelMap::collectWithin(const Eigen::Vector3f& q, float radius, std::vector<Candidate>& out) const {
  out.clear();
  const float radius_sq = radius * radius;
  forVoxelsNear(voxels_, keyOf(q), static_cast<float>(config_.voxel_size), q, &radius_sq, [&](const Voxel& voxel) {
    for (const Entry& e : voxel.entries) {
      const float d = (Eigen::Vector3f(e.x, e.y, e.z) - q).squaredNorm();
      if (d <= radius_sq) out.push_back({d, e.index});
    }
  });
}

void VoxelMap::nearestBatch(const std::vector<Eigen::Vector3f, Eigen::aligned_allocator<Eigen::Vector3f>>& queries,
                            float max_dist, std::vector<int>& indices, std::vector<float>& sq_dists) const {
  indices.assign(queries.size(), -1);
  sq_dists.assign(queries.size(), 0.0F);
  for (std::size_t i = 0; i < queries.size(); ++i) indices[i] = nearest(queries[i], max_dist, &sq_dists[i]);
}

std::shared_ptr<const VoxelMap::KdTree> VoxelMap::kdtree() const {
  const std::lock_guard<std::mutex> lock(kdtree_mutex_);
  if (cloud_->empty()) return nullptr;
  if (kdtree_ && kdtree_revision_ == revision_) return kdtree_;
  auto snapshot = std::make_shared<Cloud>(*cloud_);
  auto tree = std::make_shared<KdTree>();
  tree->setInputCloud(snapshot);
  kdtree_ = std::move(tree);
  kdtree_revision_ = revision_;
  return kdtree_;
}

}  // namespace swicp::map
