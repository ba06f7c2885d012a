#pragma once
// The scenario ground: a smooth base relief (or the heights of a recorded trajectory) shaped by the road
// cross-section — cambered carriageway with potholes, curbs, sidewalks, verges, embankments, off-road
// trails with ruts, mud and puddles — plus roughness at every scale and a grass layer of varying height.
#include <cstdint>
#include <vector>

#include "swicp/sim/roads.hpp"
#include "swicp/sim/terrain.hpp"

namespace swicp::sim {

enum class GroundStyle : std::uint8_t { urban, highway, offroad };

/// A patch of special ground (pond, concrete pad, rubble...) overriding the layout inside a circle.
struct GroundZone {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 5.0;
  std::uint16_t label = 0;
  float reflectivity = 0.2F;
  bool flat = false;   // flat surface at `level` (water) instead of following the relief
  double level = 0.0;  // for flat zones
  double roughness = 0.01;
};

class LayoutGround : public GroundSource {
 public:
  /// `recorded_heights`: use the roads' recorded z (a real trajectory) as the base relief.
  LayoutGround(const RoadNetwork& roads, GroundStyle style, std::uint64_t seed, bool recorded_heights);
  void addZone(const GroundZone& zone) { zones_.push_back(zone); }
  [[nodiscard]] const std::vector<GroundZone>& zones() const { return zones_; }

  /// The base relief without road shaping or roughness: what a vehicle's suspension averages over.
  [[nodiscard]] double baseHeight(double x, double y) const;
  /// Ground height including curbs, camber and embankments but no roughness (object placement).
  [[nodiscard]] double surfaceHeight(double x, double y) const;
  /// Inside a flat zone (pad, pond) or on the shoulder graded to its level: earthworks, not terrain.
  [[nodiscard]] bool levelled(double x, double y) const;

  void fillChunk(double x0, double y0, double cell, int n, float* heights, float* grass, std::uint16_t* labels,
                 float* reflectivity) const override;

 private:
  struct Surface {
    double height = 0.0;
    double grass = 0.0;
    std::uint16_t label = 0;
    float reflectivity = 0.2F;
  };
  [[nodiscard]] double base(double x, double y, const RoadQuery& q) const;
  [[nodiscard]] Surface evaluate(double x, double y, const RoadQuery& q, bool detail) const;
  [[nodiscard]] Surface urban(double x, double y, const RoadQuery& q, double b, bool detail) const;
  [[nodiscard]] Surface highway(double x, double y, const RoadQuery& q, double b, bool detail) const;
  [[nodiscard]] Surface offroad(double x, double y, const RoadQuery& q, double b, bool detail) const;
  [[nodiscard]] double hash01(double x, double y, std::uint64_t salt) const;
  [[nodiscard]] double pothole(double x, double y) const;
  bool applyZone(double x, double y, double b, bool detail, Surface& s) const;
  /// The flat zone the ground at (x, y) with base height b is graded to, and the grading's share
  /// (1 inside the zone and at its rim, falling to 0 across the shoulder); nullptr away from them all.
  [[nodiscard]] const GroundZone* gradingZone(double x, double y, double b, double& share) const;
  /// Height offset grading the ground outside a flat zone into its level (0 away from every zone).
  [[nodiscard]] double flatZoneShoulder(double x, double y, double b) const;

  const RoadNetwork& roads_;
  GroundStyle style_;
  std::uint64_t seed_;
  bool recorded_;
  std::vector<GroundZone> zones_;
};

}  // namespace swicp::sim
