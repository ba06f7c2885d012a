#include "swicp/sim/roads.hpp"

#include <algorithm>
#include <cmath>

namespace swicp::sim {

namespace {
std::int64_t bucketKey(std::int64_t bx, std::int64_t by) { return (bx << 32) ^ (by & 0xFFFFFFFFLL); }
}  // namespace

int RoadNetwork::add(Road road) {
  roads_.push_back(std::move(road));
  const int r = static_cast<int>(roads_.size()) - 1;
  indexRoad(r);
  dirty_ = true;
  return r;
}

void RoadNetwork::indexRoad(int r) {
  const Road& road = roads_[static_cast<std::size_t>(r)];
  const double len = road.path.length();
  if (len <= 0.0) return;
  const int n = std::max(1, static_cast<int>(std::ceil(len / kSegment)));
  for (int k = 0; k < n; ++k) {
    const double s0 = len * k / n;
    const double s1 = len * (k + 1) / n;
    const PathSample a = road.path.at(s0);
    const PathSample b = road.path.at(s1);
    RoadSegment seg{a.position, b.position, s0, a.z, b.z, r};
    const auto id = static_cast<std::uint32_t>(segments_.size());
    segments_.push_back(seg);
    const auto bx0 = static_cast<std::int64_t>(std::floor(std::min(seg.a.x(), seg.b.x()) / kBucket));
    const auto bx1 = static_cast<std::int64_t>(std::floor(std::max(seg.a.x(), seg.b.x()) / kBucket));
    const auto by0 = static_cast<std::int64_t>(std::floor(std::min(seg.a.y(), seg.b.y()) / kBucket));
    const auto by1 = static_cast<std::int64_t>(std::floor(std::max(seg.a.y(), seg.b.y()) / kBucket));
    for (auto bx = bx0; bx <= bx1; ++bx)
      for (auto by = by0; by <= by1; ++by) buckets_.emplace_back(bucketKey(bx, by), id);
  }
}

void RoadNetwork::ensureSorted() const {
  if (!dirty_) return;
  sorted_buckets_ = buckets_;
  std::sort(sorted_buckets_.begin(), sorted_buckets_.end());
  dirty_ = false;
}

std::vector<RoadSegment> RoadNetwork::segmentsNear(double x0, double y0, double x1, double y1, double margin) const {
  ensureSorted();
  std::vector<std::uint32_t> ids;
  const auto bx0 = static_cast<std::int64_t>(std::floor((x0 - margin) / kBucket));
  const auto bx1 = static_cast<std::int64_t>(std::floor((x1 + margin) / kBucket));
  const auto by0 = static_cast<std::int64_t>(std::floor((y0 - margin) / kBucket));
  const auto by1 = static_cast<std::int64_t>(std::floor((y1 + margin) / kBucket));
  for (auto bx = bx0; bx <= bx1; ++bx) {
    for (auto by = by0; by <= by1; ++by) {
      const std::int64_t key = bucketKey(bx, by);
      auto it = std::lower_bound(sorted_buckets_.begin(), sorted_buckets_.end(), std::make_pair(key, std::uint32_t{0}));
      for (; it != sorted_buckets_.end() && it->first == key; ++it) ids.push_back(it->second);
    }
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<RoadSegment> out;
  out.reserve(ids.size());
  for (auto id : ids) out.push_back(segments_[id]);
  return out;
}

RoadQuery RoadNetwork::nearestAmong(const std::vector<RoadSegment>& segments, double x, double y) {
  RoadQuery best;
  double best_d2 = 1e18;
  const Eigen::Vector2d p(x, y);
  const RoadSegment* best_seg = nullptr;
  double best_f = 0.0;
  for (const auto& seg : segments) {
    const Eigen::Vector2d ab = seg.b - seg.a;
    const double l2 = ab.squaredNorm();
    const double f = l2 > 0.0 ? std::clamp((p - seg.a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    const double d2 = (seg.a + f * ab - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_seg = &seg;
      best_f = f;
    }
  }
  if (best_seg == nullptr) return best;
  const Eigen::Vector2d ab = best_seg->b - best_seg->a;
  const double len = ab.norm();
  const Eigen::Vector2d rel = p - best_seg->a;
  const double cross = len > 0.0 ? (ab.x() * rel.y() - ab.y() * rel.x()) / len : 0.0;
  best.road = best_seg->road;
  best.distance = std::sqrt(best_d2);
  best.lateral = cross >= 0.0 ? best.distance : -best.distance;
  best.s = best_seg->s_a + best_f * len;
  best.z = best_seg->z_a + best_f * (best_seg->z_b - best_seg->z_a);
  return best;
}

RoadQuery RoadNetwork::nearest(double x, double y, double max_distance) const {
  return nearestAmong(segmentsNear(x, y, x, y, max_distance), x, y);
}

RoadQuery RoadNetwork::innermost(const std::vector<RoadSegment>& segments, double x, double y) const {
  // segmentsNear returns each road's segments contiguously: find each road's nearest segment in one
  // pass, then keep the road with the smallest distance beyond its curb.
  RoadQuery best;
  double best_key = 1e18;
  std::size_t i = 0;
  while (i < segments.size()) {
    std::size_t j = i;
    while (j < segments.size() && segments[j].road == segments[i].road) ++j;
    double min_d2 = 1e18;
    for (std::size_t k = i; k < j; ++k) {
      const Eigen::Vector2d ab = segments[k].b - segments[k].a;
      const Eigen::Vector2d ap = Eigen::Vector2d(x, y) - segments[k].a;
      const double l2 = ab.squaredNorm();
      const double f = l2 > 0.0 ? std::clamp(ap.dot(ab) / l2, 0.0, 1.0) : 0.0;
      min_d2 = std::min(min_d2, (ap - f * ab).squaredNorm());
    }
    const double key = std::sqrt(min_d2) - roads_[static_cast<std::size_t>(segments[i].road)].curbOffset();
    if (key < best_key) {
      best_key = key;
      best = nearestAmong(std::vector<RoadSegment>(segments.begin() + static_cast<std::ptrdiff_t>(i),
                                                   segments.begin() + static_cast<std::ptrdiff_t>(j)),
                          x, y);
    }
    i = j;
  }
  return best;
}

double RoadNetwork::clearance(double x, double y) const {
  double best = 1e9;
  for (const auto& seg : segmentsNear(x, y, x, y, 40.0)) {
    const Road& r = roads_[static_cast<std::size_t>(seg.road)];
    const RoadQuery q = nearestAmong({seg}, x, y);
    best = std::min(best, q.distance - r.outerEdge());
  }
  return best;
}

}  // namespace swicp::sim
