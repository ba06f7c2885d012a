#pragma once
// Scan point -> nearest map point within a maximum distance, queried in parallel.
//
// Two target indexes: a swicp::map::VoxelMap (setTargetMap: its own voxel-hash index, no KD-tree is
// ever built) or a plain pcl::PointCloud<MapPoint> (setInputTarget: the base class's KD-tree, built
// once per target). The output does not depend on the thread count: every query writes its own slot
// and the slots are compacted in source-index order.
//
// PCL 1.13 quirk handled here: CorrespondenceEstimationBase's constructor does not compile when the
// source and target point types differ (it stores a source KD-tree in a target-typed pointer), so this
// header declares explicit specialisations of that constructor for the instantiated source types.
#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <pcl/correspondence.h>
#include <pcl/point_types.h>
#include <pcl/registration/correspondence_estimation.h>
#include <pcl/search/kdtree.h>

#include "swicp/core/point_types.hpp"
#include "swicp/map/voxel_map.hpp"

// Declared here, defined in map_correspondence_estimation.cpp (see the header comment).
template <>
pcl::registration::CorrespondenceEstimationBase<swicp::ScanPoint, swicp::MapPoint,
                                                float>::CorrespondenceEstimationBase();
template <>
pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, swicp::MapPoint, float>::CorrespondenceEstimationBase();

namespace swicp::registration {

template <typename PointSource = ScanPoint>
class MapCorrespondenceEstimation
    : public pcl::registration::CorrespondenceEstimationBase<PointSource, MapPoint, float> {
 public:
  using Base = pcl::registration::CorrespondenceEstimationBase<PointSource, MapPoint, float>;
  using Ptr = std::shared_ptr<MapCorrespondenceEstimation>;
  using ConstPtr = std::shared_ptr<const MapCorrespondenceEstimation>;
  using Vector3fVector = std::vector<Eigen::Vector3f, Eigen::aligned_allocator<Eigen::Vector3f>>;

  MapCorrespondenceEstimation();

  /// Query this map (and make its live cloud the target). Pass nullptr to go back to a plain cloud.
  void setTargetMap(std::shared_ptr<const map::VoxelMap> map);
  [[nodiscard]] const std::shared_ptr<const map::VoxelMap>& targetMap() const { return map_; }

  /// Worker threads for the queries; 0 = std::thread::hardware_concurrency().
  void setNumberOfThreads(unsigned threads);
  [[nodiscard]] unsigned numberOfThreads() const { return threads_; }

  /// PCL interface: input source (by indices_) -> target; index_query is the source index,
  /// `distance` the squared distance.
  void determineCorrespondences(pcl::Correspondences& correspondences,
                                double max_distance = std::numeric_limits<double>::max()) override;
  /// Keeps i -> j only when source point i is also the nearest source point of target point j.
  void determineReciprocalCorrespondences(pcl::Correspondences& correspondences,
                                          double max_distance = std::numeric_limits<double>::max()) override;
  typename Base::Ptr clone() const override;

  /// The fast path SemanticICP uses: queries are already transformed positions (target frame);
  /// correspondence k has index_query = position in `queries`. Returns false when no target is set.
  /// Keeps the queries' nearby map points for the next call, so one estimator serves one caller at a
  /// time (as PCL's estimators do).
  bool matchPoints(const Vector3fVector& queries, double max_distance, pcl::Correspondences& correspondences);

  /// Nearest target point of one query within max_distance (-1 if none); the index is ready first.
  int nearest(const Eigen::Vector3f& query, float max_distance, float* sq_distance) const;

  /// Builds the KD-tree of a plain target cloud if it changed; true when a target can be queried.
  bool prepareTarget();

 private:
  void queryAll(const Vector3fVector& queries, float max_distance, std::vector<int>& match,
                std::vector<float>& sq_distance) const;

  std::shared_ptr<const map::VoxelMap> map_;
  unsigned threads_ = 1;
  /// One per chunk of a batch: ICP asks for the same scan points, moved a little, every iteration.
  mutable std::vector<map::VoxelMap::QueryCache> query_caches_;
};

extern template class MapCorrespondenceEstimation<ScanPoint>;
extern template class MapCorrespondenceEstimation<pcl::PointXYZ>;

}  // namespace swicp::registration
