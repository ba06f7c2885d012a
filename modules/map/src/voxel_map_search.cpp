// Neighbour queries over the voxel hash (see voxel_walk.hpp for why they are exact and cheap).
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>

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

namespace {

// One process-wide counter, so that no two map states, of one map or of two, share a revision.
std::atomic<std::uint64_t> g_last_revision{0};

// The query cache keeps, per query, the map points a move of up to the slack could make its nearest:
// ICP's later iterations move a scan by millimetres to centimetres; the first iteration after a poor
// prediction may move it more, and then the second gathers anew. The slack is a quarter of the
// correspondence distance, but at most a fifth of a voxel: what a query gathers grows with the cube
// of the slack, while the moves it must cover do not grow with the distance (a wide distance is a
// cautious one, set by the motion seen, not by how far ICP moves a scan between iterations).
constexpr float kGatherSlack = 0.25F;
constexpr float kMaxSlackVoxels = 0.2F;
constexpr float kMaxCachedVoxels = 3.0F;
constexpr std::size_t kMissShare = 4;   // gather anew when more than 1 / kMissShare of the queries are not covered
constexpr float kRadiusMargin = 1e-4F;  // covers the float rounding of the gathering test

/// The squared distance of a map entry to q, formed alike on every path so that the paths agree bit for bit.
template <typename EntryT>
float squaredDistance(const EntryT& e, const Eigen::Vector3f& q) {
  const float dx = e.x - q.x();
  const float dy = e.y - q.y();
  const float dz = e.z - q.z();
  return dx * dx + dy * dy + dz * dz;
}

/// Keeps the lexicographically smallest (distance, index) seen, whatever the visiting order.
inline void keepNearer(float d, int index, float& best_sq, int& best) {
  if (d < best_sq || (d == best_sq && (best < 0 || index < best))) {
    best_sq = d;
    best = index;
  }
}

float sq(float v) { return v * v; }

/// How far around a query the cache gathers, given the distance to its nearest map point (infinity: none).
float reachFrom(float nearest, float max_dist, float slack) {
  return std::min(nearest + 2.0F * slack, max_dist + slack);
}

}  // namespace

float VoxelMap::gatherSlack(float max_dist) const {
  return std::min(kGatherSlack * max_dist, kMaxSlackVoxels * static_cast<float>(config_.voxel_size));
}

void VoxelMap::bumpRevision() { revision_ = g_last_revision.fetch_add(1) + 1; }

int VoxelMap::nearestWithin(const Eigen::Vector3f& q, float max_sq, float* sq_dist) const {
  float best_sq = max_sq;
  int best = -1;
  detail::forVoxelsNear(voxels_, static_cast<float>(config_.voxel_size), inverse_voxel_size_, q, &best_sq,
                        [&](const Voxel& voxel, float /*gap_sq*/) {
                          for (const Entry& e : voxel.entries)
                            keepNearer(squaredDistance(e, q), static_cast<int>(e.index), best_sq, best);
                        });
  if (best >= 0 && sq_dist != nullptr) *sq_dist = best_sq;
  return best;
}

bool VoxelMap::covered(const QueryCache& cache, std::size_t i, const Eigen::Vector3f& q, float max_dist) {
  // The point nearest to the centre was gathered; moved by m, the query's nearest lies within
  // min(nearest + m, max_dist) of it, so within that + m of the centre. A non-finite centre (a query
  // that was not gathered) or query fails the comparison.
  const float moved = (q - cache.centres[i]).norm();
  const float needed = std::min(cache.nearest[i] + moved, max_dist) + moved;
  return needed <= cache.reach[i] * (1.0F - kRadiusMargin);
}

bool VoxelMap::serves(const QueryCache& cache, const Eigen::Vector3f* queries, std::size_t count,
                      float max_dist) const {
  if (cache.revision != revision_ || cache.centres.size() != count) return false;
  std::size_t misses = 0;
  for (std::size_t i = 0; i < count; ++i) {
    // A query the map cannot hold finds nothing either way; gathering again would not change that.
    const bool never_gathered = !storable(queries[i]) && !cache.centres[i].allFinite();
    misses += covered(cache, i, queries[i], max_dist) || never_gathered ? 0U : 1U;
  }
  return misses * kMissShare <= count;
}

void VoxelMap::gather(QueryCache& cache, const Eigen::Vector3f* queries, std::size_t count, float max_dist,
                      int* indices, float* sq_dists) const {
  cache.revision = revision_;
  cache.centres.assign(queries, queries + count);
  cache.nearest.assign(count, std::numeric_limits<float>::infinity());
  cache.reach.assign(count, 0.0F);
  cache.begin.assign(count + 1, 0);
  cache.entries.clear();
  const float slack = gatherSlack(max_dist);
  for (std::size_t i = 0; i < count; ++i) {
    cache.begin[i] = static_cast<std::uint32_t>(cache.entries.size());
    prefetchAhead(i, count, [queries](std::size_t j) { return queries[j]; });
    const Eigen::Vector3f& q = queries[i];
    if (!storable(q)) {
      // Never served from the cache (no centre); answered as nearest() answers it, which near the
      // storable range's edge may still find a map point.
      cache.centres[i] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
      indices[i] = nearest(q, max_dist, &sq_dists[i]);
      continue;
    }
    // One walk finds the answer and gathers: it keeps every point within the reach the nearest so far
    // allows (which only shrinks), so it visits what nearest() would and the few voxels the slack adds.
    const float max_sq = max_dist * max_dist;
    float best_sq = max_sq;  // as nearestWithin() sets it, so that the answers agree bit for bit
    int best = -1;
    float reach_sq = sq(max_dist + slack);
    detail::forVoxelsNear(voxels_, static_cast<float>(config_.voxel_size), inverse_voxel_size_, q, &reach_sq,
                          [&](const Voxel& voxel, float /*gap_sq*/) {
                            for (const Entry& e : voxel.entries) {
                              const float d = squaredDistance(e, q);
                              if (d > reach_sq) continue;
                              cache.entries.push_back(e);
                              keepNearer(d, static_cast<int>(e.index), best_sq, best);
                            }
                            if (best >= 0) reach_sq = sq(reachFrom(std::sqrt(best_sq), max_dist, slack));
                          });
    indices[i] = best;
    if (best >= 0) {
      sq_dists[i] = best_sq;
      cache.nearest[i] = std::sqrt(best_sq);
    }
    cache.reach[i] = reachFrom(cache.nearest[i], max_dist, slack);
    // Points gathered while the reach was wider than it ended are dropped: the list holds what a walk
    // with the final reach would have kept (the order may differ; answers do not depend on it).
    const float final_sq = sq(cache.reach[i]);
    const auto first = cache.entries.begin() + cache.begin[i];
    cache.entries.erase(
        std::remove_if(first, cache.entries.end(), [&](const Entry& e) { return squaredDistance(e, q) > final_sq; }),
        cache.entries.end());
  }
  cache.begin[count] = static_cast<std::uint32_t>(cache.entries.size());
}

void VoxelMap::nearestBatch(const Eigen::Vector3f* queries, std::size_t count, float max_dist, int* indices,
                            float* sq_dists, QueryCache& cache) const {
  // Distances beyond a few voxels (the recovery search's coarse stage) would walk and gather too many
  // voxels per query to pay off, and are rare; at tiny ones the float margin of covered() would not hold.
  const auto voxel = static_cast<float>(config_.voxel_size);
  const bool cacheable =
      std::isfinite(max_dist) && max_dist >= 1e-3F * voxel && max_dist <= kMaxCachedVoxels * voxel && !voxels_.empty();
  if (!cacheable) return nearestBatch(queries, count, max_dist, indices, sq_dists);
  if (!serves(cache, queries, count, max_dist)) return gather(cache, queries, count, max_dist, indices, sq_dists);
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3f& q = queries[i];
    if (!covered(cache, i, q, max_dist)) {
      indices[i] = nearest(q, max_dist, &sq_dists[i]);
      continue;
    }
    float best_sq = max_dist * max_dist;  // as nearest() sets it
    int best = -1;
    for (std::uint32_t c = cache.begin[i]; c < cache.begin[i + 1]; ++c) {
      const Entry& e = cache.entries[c];
      keepNearer(squaredDistance(e, q), static_cast<int>(e.index), best_sq, best);
    }
    indices[i] = best;
    if (best >= 0) sq_dists[i] = best_sq;
  }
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
                            const Candidate c{squaredDistance(e, q), e.index};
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
