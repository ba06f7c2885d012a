// MapCorrespondenceEstimation, compiled once for ScanPoint and pcl::PointXYZ sources.
#include "swicp/registration/map_correspondence_estimation.hpp"

#include <algorithm>
#include <cmath>

#include "parallel.hpp"
#include "swicp/map/voxel_map.hpp"

// PCL stores the reciprocal (source) tree in a target-typed pointer, which cannot hold a source tree
// when the types differ; it stays empty: determineReciprocalCorrespondences builds a typed tree itself.

template <>
pcl::registration::CorrespondenceEstimationBase<swicp::ScanPoint, swicp::MapPoint,
                                                float>::CorrespondenceEstimationBase()
    : corr_name_("CorrespondenceEstimationBase"),
      tree_(new pcl::search::KdTree<swicp::MapPoint>),
      tree_reciprocal_(),
      target_cloud_updated_(true),
      source_cloud_updated_(true),
      force_no_recompute_(false),
      force_no_recompute_reciprocal_(false) {}

template <>
pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, swicp::MapPoint, float>::CorrespondenceEstimationBase()
    : corr_name_("CorrespondenceEstimationBase"),
      tree_(new pcl::search::KdTree<swicp::MapPoint>),
      tree_reciprocal_(),
      target_cloud_updated_(true),
      source_cloud_updated_(true),
      force_no_recompute_(false),
      force_no_recompute_reciprocal_(false) {}

namespace swicp::registration {
namespace {

MapPoint queryPoint(const Eigen::Vector3f& q) {
  MapPoint p;
  p.x = q.x(), p.y = q.y(), p.z = q.z();
  return p;
}

template <typename PointT>
bool finitePoint(const PointT& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

}  // namespace

template <typename PointSource>
MapCorrespondenceEstimation<PointSource>::MapCorrespondenceEstimation() {
  this->corr_name_ = "MapCorrespondenceEstimation";
}

template <typename PointSource>
void MapCorrespondenceEstimation<PointSource>::setTargetMap(std::shared_ptr<const map::VoxelMap> map) {
  map_ = std::move(map);
  if (map_) {
    this->target_ = map_->cloudPtr();
    this->target_cloud_updated_ = false;  // the map's own index answers the queries
  } else {
    this->target_.reset();
    this->target_cloud_updated_ = true;
  }
}

template <typename PointSource>
void MapCorrespondenceEstimation<PointSource>::setNumberOfThreads(unsigned threads) {
  threads_ = detail::resolveThreads(threads);
}

template <typename PointSource>
bool MapCorrespondenceEstimation<PointSource>::prepareTarget() {
  if (map_) {
    // setInputTarget() with another cloud after setTargetMap() means the caller switched to a cloud.
    if (this->target_ == map_->cloudPtr()) return true;
    map_.reset();
    this->target_cloud_updated_ = true;
  }
  if (!this->target_ || this->target_->empty()) return false;
  if (this->target_cloud_updated_ && !this->force_no_recompute_) {
    if (this->target_indices_)
      this->tree_->setInputCloud(this->target_, this->target_indices_);
    else
      this->tree_->setInputCloud(this->target_);
    this->target_cloud_updated_ = false;
  }
  return true;
}

template <typename PointSource>
int MapCorrespondenceEstimation<PointSource>::nearest(const Eigen::Vector3f& query, float max_distance,
                                                      float* sq_distance) const {
  if (map_) return map_->nearest(query, max_distance, sq_distance);
  pcl::Indices index(1);
  std::vector<float> sq(1);
  if (this->tree_->nearestKSearch(queryPoint(query), 1, index, sq) < 1) return -1;
  if (!(sq[0] <= max_distance * max_distance)) return -1;
  if (sq_distance != nullptr) *sq_distance = sq[0];
  return index[0];
}

template <typename PointSource>
void MapCorrespondenceEstimation<PointSource>::queryAll(const Vector3fVector& queries, float max_distance,
                                                        std::vector<int>& match,
                                                        std::vector<float>& sq_distance) const {
  match.assign(queries.size(), -1);
  sq_distance.assign(queries.size(), 0.0F);
  const float max_sq = max_distance * max_distance;
  if (map_ && query_caches_.size() < threads_) query_caches_.resize(threads_);
  detail::parallelIndexedChunks(queries.size(), threads_, [&](std::size_t chunk, std::size_t begin, std::size_t end) {
    if (map_) {  // non-finite queries find nothing
      map_->nearestBatch(queries.data() + begin, end - begin, max_distance, match.data() + begin,
                         sq_distance.data() + begin, query_caches_[chunk]);
      return;
    }
    pcl::Indices index(1);
    std::vector<float> sq(1);
    for (std::size_t i = begin; i < end; ++i) {
      const Eigen::Vector3f& q = queries[i];
      if (!q.allFinite()) continue;
      if (this->tree_->nearestKSearch(queryPoint(q), 1, index, sq) > 0 && sq[0] <= max_sq) {
        match[i] = index[0];
        sq_distance[i] = sq[0];
      }
    }
  });
}

template <typename PointSource>
bool MapCorrespondenceEstimation<PointSource>::matchPoints(const Vector3fVector& queries, double max_distance,
                                                           pcl::Correspondences& correspondences) {
  correspondences.clear();
  if (!prepareTarget()) return false;
  std::vector<int> match;
  std::vector<float> sq;
  const auto max_dist = static_cast<float>(std::min(max_distance, 1e18));
  queryAll(queries, max_dist, match, sq);
  // A map estimates normals on demand: the matched points' normals are the ones the caller reads.
  if (map_) map_->updateNormals(match.data(), match.size());
  correspondences.reserve(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i)
    if (match[i] >= 0) correspondences.emplace_back(static_cast<int>(i), match[i], sq[i]);
  return true;
}

template <typename PointSource>
void MapCorrespondenceEstimation<PointSource>::determineCorrespondences(pcl::Correspondences& correspondences,
                                                                        double max_distance) {
  correspondences.clear();
  if (!prepareTarget() || !pcl::PCLBase<PointSource>::initCompute()) return;
  const auto& indices = *this->indices_;
  const auto& input = *this->input_;
  Vector3fVector queries(indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const PointSource& p = input[static_cast<std::size_t>(indices[k])];
    queries[k] = finitePoint(p) ? Eigen::Vector3f(p.x, p.y, p.z) : Eigen::Vector3f::Constant(NAN);
  }
  matchPoints(queries, max_distance, correspondences);
  for (pcl::Correspondence& c : correspondences) c.index_query = indices[static_cast<std::size_t>(c.index_query)];
  this->deinitCompute();
}

template <typename PointSource>
void MapCorrespondenceEstimation<PointSource>::determineReciprocalCorrespondences(pcl::Correspondences& correspondences,
                                                                                  double max_distance) {
  pcl::Correspondences forward;
  determineCorrespondences(forward, max_distance);
  correspondences.clear();
  if (forward.empty()) return;
  pcl::search::KdTree<PointSource> source_tree;
  source_tree.setInputCloud(this->input_, this->indices_);
  std::vector<char> keep(forward.size(), 0);
  detail::parallelChunks(forward.size(), threads_, [&](std::size_t begin, std::size_t end) {
    pcl::Indices index(1);
    std::vector<float> sq(1);
    PointSource probe;
    for (std::size_t k = begin; k < end; ++k) {
      const MapPoint& t = (*this->target_)[static_cast<std::size_t>(forward[k].index_match)];
      probe.x = t.x, probe.y = t.y, probe.z = t.z;
      keep[k] = source_tree.nearestKSearch(probe, 1, index, sq) > 0 && index[0] == forward[k].index_query;
    }
  });
  for (std::size_t k = 0; k < forward.size(); ++k)
    if (keep[k]) correspondences.push_back(forward[k]);
}

template <typename PointSource>
typename MapCorrespondenceEstimation<PointSource>::Base::Ptr MapCorrespondenceEstimation<PointSource>::clone() const {
  return std::make_shared<MapCorrespondenceEstimation>(*this);
}

template class MapCorrespondenceEstimation<ScanPoint>;
template class MapCorrespondenceEstimation<pcl::PointXYZ>;

}  // namespace swicp::registration
