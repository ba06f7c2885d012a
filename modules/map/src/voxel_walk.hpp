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

/// An offset of the block around the query's voxel, with the squared lower bound, in voxel units, of
/// the distance between a point in voxel 0 and the offset voxel.
struct BlockOffset {
  Offset offset;
  int lower_bound_cells;
};

inline int lowerBoundCells(const Offset& o) {
  int sum = 0;
  for (const int c : o) {
    const int gap = std::max(0, std::abs(c) - 1);
    sum += gap * gap;
  }
  return sum;
}

inline std::vector<BlockOffset> makeOffsets(int ring) {
  std::vector<BlockOffset> offsets;
  for (int x = -ring; x <= ring; ++x) {
    for (int y = -ring; y <= ring; ++y) {
      for (int z = -ring; z <= ring; ++z) offsets.push_back({{x, y, z}, lowerBoundCells({x, y, z})});
    }
  }
  // Sorted by the lower bound of the distance from any query in the centre voxel to the offset voxel
  // (then by closeness), so the walk can stop at the first offset beyond the current bound.
  std::stable_sort(offsets.begin(), offsets.end(), [](const BlockOffset& a, const BlockOffset& b) {
    if (a.lower_bound_cells != b.lower_bound_cells) return a.lower_bound_cells < b.lower_bound_cells;
    const Offset& p = a.offset;
    const Offset& r = b.offset;
    return p[0] * p[0] + p[1] * p[1] + p[2] * p[2] < r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  });
  return offsets;
}

// Rings up to 8 cover correspondence searches up to the odometry's largest threshold (5 m) on the
// finest map voxel allowed by default configs (0.625 m); building and sorting a ring-5 block for every
// query instead was a fifth of the run time in the first frames, while the threshold is still large.
constexpr int kCachedRings = 8;

inline const std::vector<BlockOffset>& cachedOffsets(int ring) {
  static const std::array<std::vector<BlockOffset>, kCachedRings + 1> cache = [] {
    std::array<std::vector<BlockOffset>, kCachedRings + 1> c;
    for (int r = 0; r <= kCachedRings; ++r) c[static_cast<std::size_t>(r)] = makeOffsets(r);
    return c;
  }();
  return cache[static_cast<std::size_t>(ring)];
}

/// Squared distance from coordinate q to the slab of voxel index `cell` along one axis. The slab is
/// grown by a margin so that a point that floor() put into the voxel but float rounding puts a hair
/// outside it is never pruned wrongly.
inline float slabGapSq(std::int32_t cell, float voxel_size, float q) {
  const float margin = 1e-3F * voxel_size;
  const float lo = static_cast<float>(cell) * voxel_size - margin;
  const float size = voxel_size + 2.0F * margin;
  const float gap = std::max({0.0F, lo - q, q - (lo + size)});
  return gap * gap;
}

/// Squared distance from q to the (grown) box of voxel k.
inline float boxGapSq(const VoxelKey& k, float voxel_size, const Eigen::Vector3f& q) {
  return slabGapSq(k.x, voxel_size, q.x()) + slabGapSq(k.y, voxel_size, q.y()) + slabGapSq(k.z, voxel_size, q.z());
}

/// Calls visit(voxel, gap_sq) for every voxel whose box lies within sqrt(*bound_sq) of q (the bound is
/// re-read before each voxel). Walks the whole table instead when the block has more voxels than the
/// table has slots.
template <typename Table, typename Visit>
void forVoxelsNear(const Table& table, float voxel_size, float inverse_voxel_size, const Eigen::Vector3f& q,
                   const float* bound_sq, Visit&& visit) {
  const double ring_d = std::ceil(std::sqrt(static_cast<double>(*bound_sq)) / static_cast<double>(voxel_size));
  const double side = 2.0 * ring_d + 1.0;
  if (side * side * side > static_cast<double>(table.capacity())) {
    for (const auto& item : table) {
      const float gap = boxGapSq(item.first, voxel_size, q);
      if (gap <= *bound_sq) visit(item.second, gap);
    }
    return;
  }
  const VoxelKey center = voxelOf(q.x(), q.y(), q.z(), inverse_voxel_size);
  const int ring = static_cast<int>(ring_d);
  std::vector<BlockOffset> uncached;
  if (ring > kCachedRings) uncached = makeOffsets(ring);
  const std::vector<BlockOffset>& offsets = ring > kCachedRings ? uncached : cachedOffsets(ring);
  // The box gap is a sum of per-axis slab gaps, and the block has only 2 ring + 1 slabs per axis:
  // computing those once instead of three per offset was a large part of a query's arithmetic.
  // Axis a's gaps are slab[a * stride + o + ring]; only rings beyond the cached ones need the heap.
  const int stride = 2 * ring + 1;
  std::array<float, 3 * (2 * kCachedRings + 1)> cached_slab;  // filled below before any read
  std::vector<float> large_slab(ring > kCachedRings ? static_cast<std::size_t>(3 * stride) : 0);
  float* slab = ring > kCachedRings ? large_slab.data() : cached_slab.data();
  const std::array<std::int32_t, 3> c{center.x, center.y, center.z};
  for (int a = 0; a < 3; ++a) {
    for (int o = -ring; o <= ring; ++o) slab[a * stride + o + ring] = slabGapSq(c[a] + o, voxel_size, q[a]);
  }
  const float cell_sq = voxel_size * voxel_size * (1.0F - 1e-3F);  // margin as in slabGapSq
  for (const BlockOffset& b : offsets) {
    if (static_cast<float>(b.lower_bound_cells) * cell_sq > *bound_sq) break;  // all later ones are farther
    const Offset& o = b.offset;
    const float gap = slab[o[0] + ring] + slab[stride + o[1] + ring] + slab[2 * stride + o[2] + ring];
    if (gap > *bound_sq) continue;
    if (const auto* voxel = table.find({center.x + o[0], center.y + o[1], center.z + o[2]})) visit(*voxel, gap);
  }
}

}  // namespace swicp::map::detail
