#include <algorithm>
#include <cmath>
#include <limits>

#include "swicp/map/voxel_map.hpp"
#include "voxel_walk.hpp"

namespace swicp::map {

VoxelMap::VoxelMap(const VoxelMapConfig& config) : config_(config), cloud_(new Cloud) {
  config_.validate();
  inverse_voxel_size_ = static_cast<float>(1.0 / config_.voxel_size);
  bumpRevision();
}

VoxelMap::~VoxelMap() = default;

VoxelKey VoxelMap::keyOf(const Eigen::Vector3f& p) const { return voxelOf(p.x(), p.y(), p.z(), inverse_voxel_size_); }

InsertStats VoxelMap::insert(const pcl::PointCloud<ScanPoint>& world_points, std::uint32_t frame) {
  bumpRevision();  // first, so that even a mutation cut short by an exception is a new state
  refreshEstimatedBounds();
  InsertStats stats;
  const auto reobservation = static_cast<float>(config_.reobservation_radius);
  const auto spacing_sq = static_cast<float>(config_.min_spacing * config_.min_spacing);
  const auto& points = world_points.points;
  const auto position_of = [&points](std::size_t i) { return Eigen::Vector3f(points[i].x, points[i].y, points[i].z); };
  for (std::size_t i = 0; i < points.size(); ++i) {
    prefetchAhead(i, points.size(), position_of);
    const ScanPoint& p = points[i];
    const Eigen::Vector3f position = position_of(i);
    if (!storable(position)) {
      ++stats.rejected_invalid;
      continue;
    }
    float sq = 0.0F;
    const int near = nearest(position, reobservation, &sq);
    if (near >= 0) reobserve(static_cast<std::uint32_t>(near), p, frame, stats);
    if (near >= 0 && sq < spacing_sq) {
      ++stats.rejected_spacing;
      continue;
    }
    Voxel& voxel = voxels_[keyOf(position)];
    if (voxel.entries.size() >= config_.max_points_per_voxel) {
      ++stats.rejected_full;
      continue;
    }
    markNeighbourhoodChanged(position);
    addPoint(p, position, voxel, frame);
    ++stats.added;
  }
  stats.normals_recomputed = updateEagerly();
  return stats;
}

void VoxelMap::addPoint(const ScanPoint& p, const Eigen::Vector3f& position, Voxel& voxel, std::uint32_t frame) {
  const auto index = static_cast<std::uint32_t>(cloud_->size());
  PointState state;
  state.labels = LabelEvidence(p.label, p.probability);
  state.intensity_sum = std::isfinite(p.intensity) ? p.intensity : 0.0F;
  // No neighbourhood yet: any point within the normal radius changes it.
  state.neighbourhood_sq = static_cast<float>(config_.normal_radius * config_.normal_radius);

  MapPoint m;
  m.x = position.x();
  m.y = position.y();
  m.z = position.z();
  m.intensity = state.intensity_sum;
  m.label = state.labels.label();
  m.probability = state.labels.probability();
  m.observations = 1;
  m.last_seen = frame;
  cloud_->push_back(m);
  state_.push_back(state);
  is_dirty_.push_back(0);
  voxel.entries.push_back({m.x, m.y, m.z, index});
  markDirty(index);  // due for an estimate, so not in the voxel's bound (see markNeighbourhoodChanged)
}

void VoxelMap::reobserve(std::uint32_t index, const ScanPoint& p, std::uint32_t frame, InsertStats& stats) {
  MapPoint& m = (*cloud_)[index];
  if (m.last_seen == frame) return;  // once per frame, whatever the number of scan points nearby
  PointState& state = state_[index];
  ++m.observations;
  m.last_seen = frame;
  state.labels.vote(p.label, p.probability);
  if (std::isfinite(p.intensity)) state.intensity_sum += p.intensity;
  m.label = state.labels.label();
  m.probability = state.labels.probability();
  m.intensity = state.intensity_sum / static_cast<float>(state.labels.votes());
  ++stats.reobserved;
}

void VoxelMap::markNeighbourhoodChanged(const Eigen::Vector3f& changed_point) {
  const auto radius_sq = static_cast<float>(config_.normal_radius * config_.normal_radius);
  const std::size_t refresh = config_.normal_refresh_changes;
  detail::forVoxelsNear(voxels_, static_cast<float>(config_.voxel_size), inverse_voxel_size_, changed_point, &radius_sq,
                        [&](const Voxel& voxel, float gap_sq) {
                          if (gap_sq > voxel.max_neighbourhood_sq) return;
                          for (const Entry& e : voxel.entries) {
                            // A point already due for an estimate gains nothing from counting more
                            // changes (the estimate resets the count). A lazy map holds many such points.
                            if (is_dirty_[e.index] != 0) continue;
                            const float d = (Eigen::Vector3f(e.x, e.y, e.z) - changed_point).squaredNorm();
                            // A point's k nearest change only if the new (or removed) point is not
                            // beyond its farthest one.
                            PointState& state = state_[e.index];
                            if (d > state.neighbourhood_sq) continue;
                            if (state.changes < std::numeric_limits<std::uint16_t>::max()) ++state.changes;
                            // A point without a normal may just have reached enough neighbours: always retry.
                            const bool has_normal = (*cloud_)[e.index].planarity > 0.0F;
                            if (!has_normal || state.changes >= refresh) markDirty(e.index);
                          }
                        });
}

void VoxelMap::refreshVoxelBound(const Eigen::Vector3f& point_in_voxel) {
  Voxel& voxel = voxels_.at(keyOf(point_in_voxel));
  voxel.max_neighbourhood_sq = 0.0F;
  for (const Entry& e : voxel.entries) {
    if (is_dirty_[e.index] != 0) continue;  // skipped by markNeighbourhoodChanged anyway
    voxel.max_neighbourhood_sq = std::max(voxel.max_neighbourhood_sq, state_[e.index].neighbourhood_sq);
  }
}

void VoxelMap::clear() {
  bumpRevision();
  cloud_->clear();
  state_.clear();
  voxels_.clear();
  is_dirty_.clear();
  estimated_.clear();
}

VoxelMap::Cloud VoxelMap::exportCloud() const {
  updateAllNormals();
  std::vector<const Voxels::Item*> ordered;
  ordered.reserve(voxels_.size());
  for (const auto& item : voxels_) ordered.push_back(&item);
  std::sort(ordered.begin(), ordered.end(), [](const auto* a, const auto* b) { return a->first < b->first; });
  Cloud out;
  out.reserve(cloud_->size());
  for (const auto* item : ordered) {
    for (const Entry& e : item->second.entries) out.push_back((*cloud_)[e.index]);
  }
  return out;
}

}  // namespace swicp::map
