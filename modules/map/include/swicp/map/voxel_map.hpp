#pragma once
// The world-frame local map that scans are registered against.
//
// Points live in one contiguous pcl::PointCloud<MapPoint> (so PCL code can use points() directly)
// and are indexed by a hash of integer voxel coordinates. Nearest-neighbour queries search the
// voxels around the query (KISS-ICP style) and need no index rebuild when the map changes; the
// numbers behind that choice are in docs/performance.md ("VoxelMap"). A PCL KD-tree over the same
// points is available on demand for PCL components that insist on one.
//
// Normals are a cache: with config().lazy_normals (the default) a point whose neighbourhood changed
// keeps its old normal (or none) until updateNormals() or updateAllNormals() estimates it; the result
// is the same whichever call does it, since an estimate reads only the current positions.
//
// Thread safety: every const member may be called from many threads at once, as long as no thread
// mutates the map (insert, removeFarFrom, clear) at the same time. The two normal updates are const
// and serialised; a thread reads current normals only of points it has updated itself (a point stays
// current until the next mutation, so no other update writes it meanwhile).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include <Eigen/Core>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>

#include "swicp/core/point_types.hpp"
#include "swicp/map/label_evidence.hpp"
#include "swicp/map/voxel_key.hpp"
#include "swicp/map/voxel_map_config.hpp"
#include "swicp/map/voxel_table.hpp"

namespace swicp::map {

/// What one insert() did.
struct InsertStats {
  std::size_t added = 0;               // new map points
  std::size_t reobserved = 0;          // map points whose observation count went up
  std::size_t rejected_spacing = 0;    // scan points within min_spacing of a map point
  std::size_t rejected_full = 0;       // scan points whose voxel was full
  std::size_t rejected_invalid = 0;    // non-finite scan points, or beyond ±kMaxCoordinate
  std::size_t normals_recomputed = 0;  // points whose normal was re-estimated (0 with lazy_normals)
};

class VoxelMap {
 public:
  using Cloud = pcl::PointCloud<MapPoint>;
  using KdTree = pcl::KdTreeFLANN<MapPoint>;
  /// World coordinates beyond ±1000 km are rejected: their voxel indices would overflow int32.
  static constexpr float kMaxCoordinate = 1e6F;

  /// Throws swicp::Error when the config is invalid.
  explicit VoxelMap(const VoxelMapConfig& config = {});
  ~VoxelMap();
  VoxelMap(const VoxelMap&) = delete;
  VoxelMap& operator=(const VoxelMap&) = delete;

  [[nodiscard]] const VoxelMapConfig& config() const { return config_; }

  /// Threads (std::thread chunks) used to re-estimate normals inside insert()/removeFarFrom()
  /// (default 1; results do not depend on it). Queries are not affected: callers parallelise those themselves.
  void setThreads(std::size_t threads) { threads_ = threads == 0 ? 1 : threads; }
  [[nodiscard]] std::size_t threads() const { return threads_; }

  /// Fuses world-frame points observed in `frame`: a point within min_spacing of a map point, or
  /// landing in a full voxel, is not added. The map point nearest to each scan point, when within
  /// reobservation_radius, gains one observation (and one label vote, see label_evidence.hpp) per frame,
  /// and its last_seen becomes `frame`. Normals are then re-estimated only for points whose k-neighbourhood
  /// changed: at once when they have no normal, otherwise after config().normal_refresh_changes changes. Points are
  /// processed in the given order, so equal input gives an equal map.
  InsertStats insert(const pcl::PointCloud<ScanPoint>& world_points, std::uint32_t frame);

  /// Drops every point farther than config().max_radius from `center` (one batched pass; returns how
  /// many). Neighbours of removed points get their normals re-estimated.
  std::size_t removeFarFrom(const Eigen::Vector3d& center);

  void clear();

  [[nodiscard]] std::size_t size() const { return cloud_->size(); }
  [[nodiscard]] bool empty() const { return cloud_->empty(); }
  [[nodiscard]] std::size_t voxelCount() const { return voxels_.size(); }

  /// The live points. References and indices are invalidated by the next mutation. With lazy_normals,
  /// only the normals of points passed to updateNormals() (or after updateAllNormals()) are current.
  [[nodiscard]] const Cloud& points() const { return *cloud_; }
  /// The same live cloud as a PCL shared pointer (e.g. for setInputTarget); its contents follow the map.
  [[nodiscard]] Cloud::ConstPtr cloudPtr() const { return cloud_; }

  /// Index into points() of the point nearest to q within max_dist (ties: lower index), or -1.
  /// sq_dist (may be null) receives the squared distance, or is left untouched when -1 is returned.
  [[nodiscard]] int nearest(const Eigen::Vector3f& q, float max_dist, float* sq_dist) const;

  /// nearest() for many queries; indices[i] = -1 and sq_dists[i] = 0 where none is within max_dist.
  void nearestBatch(const std::vector<Eigen::Vector3f, Eigen::aligned_allocator<Eigen::Vector3f>>& queries,
                    float max_dist, std::vector<int>& indices, std::vector<float>& sq_dists) const;
  /// The same over queries[0, count) into the caller's indices[0, count) and sq_dists[0, count), for callers
  /// that split a batch; where no point is within max_dist, indices[i] = -1 and sq_dists[i] is left untouched.
  void nearestBatch(const Eigen::Vector3f* queries, std::size_t count, float max_dist, int* indices,
                    float* sq_dists) const;

  /// The map points near a batch of queries, kept between calls of the nearestBatch overload below so
  /// that the same queries moved a little (ICP's iterations over one scan) scan a short contiguous list
  /// each instead of walking the voxel table again (a walk is mostly cache misses). Opaque (defined
  /// below); one per batch, or per chunk of a batch split across threads.
  class QueryCache;
  /// nearestBatch() through `cache`, with the same results bit for bit. A query is answered from the
  /// cache when every map point that could be its nearest was gathered (same map state, and it moved
  /// little enough: see covered()); the cache is gathered anew when more than a quarter of the queries
  /// are not.
  void nearestBatch(const Eigen::Vector3f* queries, std::size_t count, float max_dist, int* indices, float* sq_dists,
                    QueryCache& cache) const;

  /// Estimates the normals of the listed points (indices into points(); negative ones are skipped) whose
  /// neighbourhood changed since their last estimate. Returns how many were estimated.
  std::size_t updateNormals(const int* indices, std::size_t count) const;
  /// The same for every point: afterwards points() carries the normals an eager map would have.
  std::size_t updateAllNormals() const;

  /// A KD-tree over a snapshot of points() (same indices, current normals), built on first use after each mutation;
  /// thread-safe; nullptr while the map is empty. A rebuild costs more than a voxel query ever saves
  /// (docs/performance.md, VoxelMap): prefer nearest().
  [[nodiscard]] std::shared_ptr<const KdTree> kdtree() const;

  /// The map sorted by voxel (x, y, z), then insertion order within a voxel: equal for equal inserts
  /// (normals updated first).
  [[nodiscard]] Cloud exportCloud() const;

  /// Fused label evidence of points()[index] (label and probability are also in the MapPoint).
  [[nodiscard]] const LabelEvidence& labelEvidence(std::size_t index) const { return state_[index].labels; }

  /// Neighbourhood changes points()[index] has seen since its normal was last estimated, counted until
  /// the point is due for a new estimate.
  [[nodiscard]] std::size_t pendingChanges(std::size_t index) const { return state_[index].changes; }

  /// Total normals estimated since construction: lets tests and benchmarks see that only changed regions are
  /// recomputed.
  [[nodiscard]] std::uint64_t normalsComputed() const;
  /// Changes with every mutation and is never shared by two maps (one process-wide counter), so callers
  /// can cache things derived from a map state.
  [[nodiscard]] std::uint64_t revision() const { return revision_; }

 private:
  /// A voxel keeps its points' positions next to their indices, so queries touch one array per voxel.
  struct Entry {
    float x, y, z;
    std::uint32_t index;
  };

 public:
  class QueryCache {
    friend class VoxelMap;
    std::uint64_t revision = 0;  // the map state the candidates were gathered from
    std::vector<Eigen::Vector3f, Eigen::aligned_allocator<Eigen::Vector3f>> centres;
    std::vector<float> nearest;        // distance from each centre to its nearest map point (infinity: none)
    std::vector<float> reach;          // every map point this close to the centre was gathered
    std::vector<std::uint32_t> begin;  // query i's candidates: entries[begin[i], begin[i + 1])
    std::vector<Entry> entries;
  };

 private:
  struct Voxel {
    std::vector<Entry> entries;
    /// Upper bound of the neighbourhood_sq of its entries that are not due for an estimate: lets a change
    /// skip voxels it cannot affect.
    float max_neighbourhood_sq = 0.0F;
  };
  /// Per-point data that the MapPoint has no room for.
  struct PointState {
    LabelEvidence labels;
    float intensity_sum = 0.0F;
    /// Squared distance of the farthest neighbour used for the normal (normal_radius² when fewer than
    /// k were found): a new point closer than this changes the neighbourhood.
    float neighbourhood_sq = 0.0F;
    /// Neighbourhood changes since the last estimate (saturating): see normal_refresh_changes.
    std::uint16_t changes = 0;
  };
  using Voxels = VoxelTable<Voxel>;
  struct Candidate {
    float sq_dist;
    std::uint32_t index;
  };

  [[nodiscard]] VoxelKey keyOf(const Eigen::Vector3f& p) const;
  /// Finite and within ±kMaxCoordinate: the map may hold it, and its voxel index does not overflow.
  [[nodiscard]] static bool storable(const Eigen::Vector3f& p);
  // A query misses the cache twice per voxel it visits (the slot, then the voxel's points), and the
  // queries of a batch do not depend on each other: fetching the home voxel's slot kSlotAhead queries
  // early, and its points kPointsAhead queries early (once the slot is cached), hides both for that voxel.
  static constexpr std::size_t kSlotAhead = 8;
  static constexpr std::size_t kPointsAhead = 4;
  void prefetchSlot(const Eigen::Vector3f& q) const;
  void prefetchPoints(const Eigen::Vector3f& q) const;
  /// Before working on item i of count: prefetches for the items kSlotAhead and kPointsAhead later.
  template <typename PositionOf>
  void prefetchAhead(std::size_t i, std::size_t count, PositionOf position_of) const {
    if (i + kSlotAhead < count) prefetchSlot(position_of(i + kSlotAhead));
    if (i + kPointsAhead < count) prefetchPoints(position_of(i + kPointsAhead));
  }
  [[nodiscard]] int nearestWithin(const Eigen::Vector3f& q, float max_sq, float* sq_dist) const;
  /// Whether `cache` holds these queries' candidates for max_dist, for all but a few of them.
  [[nodiscard]] bool serves(const QueryCache& cache, const Eigen::Vector3f* queries, std::size_t count,
                            float max_dist) const;
  /// Fills `cache` for these queries and answers them as nearestBatch() does.
  void gather(QueryCache& cache, const Eigen::Vector3f* queries, std::size_t count, float max_dist, int* indices,
              float* sq_dists) const;
  /// Every map point that could be q's nearest within max_dist was gathered around query i's centre.
  static bool covered(const QueryCache& cache, std::size_t i, const Eigen::Vector3f& q, float max_dist);
  /// The cache's slack for max_dist: how far a query may move and still be answered from what it gathered.
  [[nodiscard]] float gatherSlack(float max_dist) const;
  /// After a mutation: a new state (see revision()).
  void bumpRevision();
  /// The k nearest within radius, ascending by (distance, index).
  void nearestK(const Eigen::Vector3f& q, std::size_t k, float radius, std::vector<Candidate>& out) const;
  void addPoint(const ScanPoint& p, const Eigen::Vector3f& position, Voxel& voxel, std::uint32_t frame);
  void reobserve(std::uint32_t index, const ScanPoint& p, std::uint32_t frame, InsertStats& stats);
  void markDirty(std::uint32_t index) { is_dirty_[index] = 1; }
  void markNeighbourhoodChanged(const Eigen::Vector3f& changed_point);
  void refreshVoxelBound(const Eigen::Vector3f& point_in_voxel);
  /// Before a mutation: the voxel bounds of the points estimated since the last one (see estimated_).
  void refreshEstimatedBounds();
  /// After a mutation of an eager map: every changed point's normal, and its voxel bound.
  std::size_t updateEagerly();
  /// Estimates the listed points (already taken off is_dirty_); caller holds normals_mutex_.
  std::size_t estimateNormals(std::vector<std::uint32_t>& indices) const;
  void estimateNormal(std::uint32_t index, std::vector<Candidate>& scratch) const;
  std::vector<std::uint32_t> detachFarPoints(const Eigen::Vector3f& center, float radius);
  void compact(const std::vector<std::uint32_t>& sorted_removed);
  void movePoint(std::uint32_t from, std::uint32_t to);

  VoxelMapConfig config_;
  float inverse_voxel_size_ = 1.0F;
  Cloud::Ptr cloud_;
  Voxels voxels_;
  std::uint64_t revision_ = 0;
  std::size_t threads_ = 1;

  // The normal cache, which the const updates fill (under normals_mutex_).
  mutable std::mutex normals_mutex_;
  mutable std::vector<PointState> state_;
  /// 1 = the point's neighbourhood changed since its normal was estimated (it needs a new estimate).
  mutable std::vector<std::uint8_t> is_dirty_;
  /// Points estimated since the last mutation: their neighbourhood_sq moved, so their voxels' bounds are
  /// refreshed before the next mutation reads them (an update cannot write the voxels: they are not its).
  mutable std::vector<std::uint32_t> estimated_;
  mutable std::uint64_t normals_computed_ = 0;

  mutable std::mutex kdtree_mutex_;
  mutable std::shared_ptr<const KdTree> kdtree_;
  mutable std::uint64_t kdtree_revision_ = 0;
};

}  // namespace swicp::map

namespace swicp {
// The shared API contract names the map types at namespace swicp level as well.
using map::VoxelMap;
using map::VoxelMapConfig;
}  // namespace swicp
