#pragma once
// Internal: visiting the voxels around a query. A point within distance d of q lies in a voxel whose
// index differs from q's by at most ceil(d / voxel_size) per axis, so that block of voxels is exact;
// voxels whose box is farther than the current bound are skipped before the hash lookup, and the
// bound may shrink while walking (nearest / k-nearest), which makes the common case cheap.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "swicp/map/voxel_key.hpp"

namespace swicp::map::detail {

using Offset = std::array<int, 3>;

/// Squared lower bound, in voxel units, of the distance between a point in voxel 0 and voxel o.
inline int lowerBoundCells(const Offset& o) {
  int sum = 0;
  for (const int c : o) {
    const int gap = std::max(0, std::abs(c) - 1);
    sum += gap * gap;
  }
  return sum;
}

inline std::vector<Offset> makeOffsets(int ring) {
  std::vector<Offset> offsets;
  for (int x = -ring; x <= ring; ++x) {
    for (int y = -ring; y <= ring; ++y) {
      for (int z = -ring; z <= ring; ++z) offsets.push_back({x, y, z});
    }
  }
  // Sorted by the lower bound of the distance from any query in the centre voxel to the offset voxel
  // (then by closeness), so the walk can stop at the first offset beyond the current bound.
  std::stable_sort(offsets.begin(), offsets.end(), [](const Offset& a, const Offset& b) {
    const int la = lowerBoundCells(a);
    const int lb = lowerBoundCells(b);
    if (la != lb) return la < lb;
    return a[0] * a[0] + a[1] * a[1] + a[2] * a[2] < b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
  });
  return offsets;
}

// Rings up to 8 cover correspondence searches up to the odometry's largest threshold (5 m) on the
// finest map voxel allowed by default configs (0.625 m); building and sorting a ring-5 block for every
// query instead was a fifth of the run time in the first frames, while the threshold is still large.
constexpr int kCachedRings = 8;

inline const std::vector<Offset>& cachedOffsets(int ring) {
  static const std::array<std::vector<Offset>, kCachedRings + 1> cache = [] {
    std::array<std::vector<Offset>, kCachedRings + 1> c;
    for (int r = 0; r <= kCachedRings; ++r) c[static_cast<std::size_t>(r)] = makeOffsets(r);
    return c;
  }();
  return cache[static_cast<std::size_t>(ring)];
}

/// Squared distance from q to the box of voxel k, which is grown by a margin so that a point that
/// floor() put into k but float rounding puts a hair outside the box is never pruned wrongly.
inline float boxGapSq(const VoxelKey& k, float voxel_size, const Eigen::Vector3f& q) {
  const float margin = 1e-3F * voxel_size;
  const float lo[3] = {static_cast<float>(k.x) * voxel_size - margin, static_cast<float>(k.y) * voxel_size - margin,
                       static_cast<float>(k.z) * voxel_size - margin};
  const float size = voxel_size + 2.0F * margin;
  float sum = 0.0F;
  for (int a = 0; a < 3; ++a) {
    const float gap = std::max({0.0F, lo[a] - q[a], q[a] - (lo[a] + size)});
    sum += gap * gap;
  }
  return sum;
}

/// Calls visit(voxel, gap_sq) for every voxel whose box lies within sqrt(*bound_sq) of q (the bound is
/// re-read before each voxel). Scans the whole table instead when the block would be larger than it.
template <typename Table, typename Visit>
void forVoxelsNear(const Table& table, float voxel_size, float inverse_voxel_size, const Eigen::Vector3f& q,
                   const float* bound_sq, Visit&& visit) {
  const double ring_d = std::ceil(std::sqrt(static_cast<double>(*bound_sq)) / static_cast<double>(voxel_size));
  const double side = 2.0 * ring_d + 1.0;
  if (side * side * side > static_cast<double>(table.size())) {
    for (const auto& item : table) {
      const float gap = boxGapSq(item.first, voxel_size, q);
      if (gap <= *bound_sq) visit(item.second, gap);
    }
    return;
  }
  const VoxelKey center = voxelOf(q.x(), q.y(), q.z(), inverse_voxel_size);
  const int ring = static_cast<int>(ring_d);
  std::vector<Offset> uncached;
  if (ring > kCachedRings) uncached = makeOffsets(ring);
  const std::vector<Offset>& offsets = ring > kCachedRings ? uncached : cachedOffsets(ring);
  const float cell_sq = voxel_size * voxel_size * (1.0F - 1e-3F);  // margin as in boxGapSq
  for (const Offset& o : offsets) {
    if (static_cast<float>(lowerBoundCells(o)) * cell_sq > *bound_sq) break;  // all later ones are farther
    const VoxelKey k{center.x + o[0], center.y + o[1], center.z + o[2]};
    const float gap = boxGapSq(k, voxel_size, q);
    if (gap > *bound_sq) continue;
    if (const auto* voxel = table.find(k)) visit(*voxel, gap);
  }
}

}  // namespace swicp::map::detail
