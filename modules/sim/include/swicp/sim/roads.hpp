#pragma once
// Roads (and trails) as centre curves with a cross-section, and nearest-road queries used to lay out
// the ground (carriageway, parking, curb, sidewalk, verge) and to keep objects off the roads.
#include <cstdint>
#include <vector>

#include "swicp/sim/path.hpp"

namespace swicp::sim {

struct Road {
  Path2D path;
  double half_width = 3.5;  // carriageway half width (m)
  double parking = 0.0;     // parking strip width on each side (m)
  double verge = 0.0;       // grass strip between curb and sidewalk (m)
  double sidewalk = 0.0;    // sidewalk width beyond the verge (m); 0 = no curb
  int lanes_per_direction = 1;
  [[nodiscard]] double curbOffset() const { return half_width + parking; }
  [[nodiscard]] double outerEdge() const { return half_width + parking + verge + sidewalk; }
};

struct RoadSegment {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  double s_a = 0.0;
  double z_a = 0.0;
  double z_b = 0.0;
  int road = -1;
};

struct RoadQuery {
  int road = -1;
  double s = 0.0;        // arc length of the foot point
  double lateral = 1e9;  // signed, left of the direction of travel positive
  double distance = 1e9;
  double z = 0.0;  // the road's recorded height at the foot point (recorded trajectories)
};

class RoadNetwork {
 public:
  static constexpr double kSegment = 2.0;  // m, coarse segments for distance queries
  int add(Road road);
  [[nodiscard]] const std::vector<Road>& roads() const { return roads_; }
  [[nodiscard]] const Road& road(int i) const { return roads_[static_cast<std::size_t>(i)]; }
  /// Segments within `margin` of the box [x0,x1]x[y0,y1].
  [[nodiscard]] std::vector<RoadSegment> segmentsNear(double x0, double y0, double x1, double y1, double margin) const;
  /// Nearest road among `segments` (from segmentsNear); road = -1 when the list is empty.
  static RoadQuery nearestAmong(const std::vector<RoadSegment>& segments, double x, double y);
  /// Convenience for sparse queries (object placement): nearest road within max_distance.
  [[nodiscard]] RoadQuery nearest(double x, double y, double max_distance) const;
  /// The road whose carriageway (x,y) is deepest inside (smallest distance - curbOffset): at junctions
  /// the wider or nearer carriageway wins over a neighbour's sidewalk.
  [[nodiscard]] RoadQuery innermost(const std::vector<RoadSegment>& segments, double x, double y) const;
  /// Distance from (x,y) to the outer edge (curb+sidewalk) of the nearest road; negative inside.
  [[nodiscard]] double clearance(double x, double y) const;

 private:
  void indexRoad(int r);
  static constexpr double kBucket = 16.0;
  std::vector<Road> roads_;
  std::vector<RoadSegment> segments_;
  // bucket key -> segment ids; sorted vector of (key, id) keeps lookups deterministic and compact
  std::vector<std::pair<std::int64_t, std::uint32_t>> buckets_;
  void ensureSorted() const;
  mutable std::vector<std::pair<std::int64_t, std::uint32_t>> sorted_buckets_;
  mutable bool dirty_ = true;
};

}  // namespace swicp::sim
