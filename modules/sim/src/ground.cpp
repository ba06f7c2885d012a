#include "swicp/sim/ground.hpp"

#include <algorithm>
#include <cmath>

#include "swicp/sim/random.hpp"

namespace swicp::sim {

namespace {
constexpr double kFar = 1e8;
// Beyond this distance from a road centre the cross-section no longer shapes the ground.
constexpr double kRoadInfluence = 32.0;
double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
// SemanticKITTI ground ids
constexpr std::uint16_t kRoad = 40, kParking = 44, kSidewalk = 48, kOtherGround = 49, kLaneMarking = 60, kTerrain = 72;
// RELLIS-3D ground ids
constexpr std::uint16_t kDirt = 1, kGrass = 3, kPuddle = 31, kMud = 33, kRubble = 34;
}  // namespace

LayoutGround::LayoutGround(const RoadNetwork& roads, GroundStyle style, std::uint64_t seed, bool recorded_heights)
    : roads_(roads), style_(style), seed_(seed), recorded_(recorded_heights) {}

double LayoutGround::hash01(double x, double y, std::uint64_t salt) const {
  // World-fixed per-corner randomness on the 0.25 m lattice, identical across chunk borders.
  return unitFromHash(latticeHash(std::llround(x * 4.0), std::llround(y * 4.0), hashCombine(seed_, salt)));
}

double LayoutGround::base(double x, double y, const RoadQuery& q) const {
  if (recorded_) return q.road >= 0 ? q.z : 0.0;
  switch (style_) {
    case GroundStyle::urban:
      return 2.5 * fractalNoise(x, y, 450.0, 2, seed_ ^ 0x11);
    case GroundStyle::highway:
      return 6.0 * fractalNoise(x, y, 1600.0, 2, seed_ ^ 0x12);
    case GroundStyle::offroad:
      return 7.0 * fractalNoise(x, y, 220.0, 3, seed_ ^ 0x13);
  }
  return 0.0;
}

double LayoutGround::baseHeight(double x, double y) const {
  return base(x, y, recorded_ ? roads_.nearest(x, y, 60.0) : RoadQuery{});
}

double LayoutGround::surfaceHeight(double x, double y) const {
  const auto segs = roads_.segmentsNear(x, y, x, y, kRoadInfluence);
  return evaluate(x, y, roads_.innermost(segs, x, y), false).height;
}

double LayoutGround::pothole(double x, double y) const {
  // At most one pothole per 5 m lattice cell, placed away from the cell border.
  const double cell = 5.0;
  const auto ix = static_cast<std::int64_t>(std::floor(x / cell));
  const auto iy = static_cast<std::int64_t>(std::floor(y / cell));
  const std::uint64_t h = latticeHash(ix, iy, seed_ ^ 0x707);
  if (unitFromHash(h) > 0.10) return 0.0;
  const double cx = (static_cast<double>(ix) + 0.25 + 0.5 * unitFromHash(mix64(h + 1))) * cell;
  const double cy = (static_cast<double>(iy) + 0.25 + 0.5 * unitFromHash(mix64(h + 2))) * cell;
  const double r = 0.3 + 0.6 * unitFromHash(mix64(h + 3));
  const double depth = 0.03 + 0.06 * unitFromHash(mix64(h + 4));
  const double d = std::hypot(x - cx, y - cy);
  return d < r ? -depth * (1.0 - (d / r) * (d / r)) : 0.0;
}

bool LayoutGround::applyZone(double x, double y, double b, bool detail, Surface& s) const {
  const double shoulder = flatZoneShoulder(x, y, b);  // inside a flat zone its level replaces it
  for (const auto& z : zones_) {
    if ((Eigen::Vector2d(x, y) - z.center).squaredNorm() > z.radius * z.radius) continue;
    const double rough = detail ? z.roughness * (2.0 * hash01(x, y, 0x21) - 1.0) : 0.0;
    s.height = z.flat ? z.level : b + rough + shoulder;
    s.grass = 0.0;
    s.label = z.label;
    s.reflectivity = z.reflectivity;
    return true;
  }
  s.height += shoulder;
  return false;
}

const GroundZone* LayoutGround::gradingZone(double x, double y, double b, double& share) const {
  // A level pad or pond on a slope is cut into the hill on one side and built up on the other; the
  // ground around it is graded to its level over a shoulder at least 1 m wide and 6 times the height it
  // makes up at each point (about a 1:6 grade, 9.5 degrees: a vehicle drives it). Where the terrain
  // itself falls away from the zone more steeply than 1:6, the height to make up grows as fast as the
  // distance, so the grading reaches further, never ending in a step. Where two shoulders overlap the
  // zone listed first wins. Without this the ground met the level at a cliff, up to 0.7 m where a
  // trail ran in.
  constexpr double kGrade = 6.0, kMinShoulder = 1.0;
  for (const auto& z : zones_) {
    if (!z.flat) continue;
    const double width = std::max(kMinShoulder, kGrade * std::fabs(z.level - b));
    const double beyond = (Eigen::Vector2d(x, y) - z.center).norm() - z.radius;
    if (beyond >= width) continue;
    share = 1.0 - smoothstep(0.0, width, beyond);
    return &z;
  }
  return nullptr;
}

double LayoutGround::flatZoneShoulder(double x, double y, double b) const {
  double share = 0.0;
  const GroundZone* zone = gradingZone(x, y, b, share);
  return zone != nullptr ? share * (zone->level - b) : 0.0;
}

bool LayoutGround::levelled(double x, double y) const {
  double share = 0.0;
  return gradingZone(x, y, baseHeight(x, y), share) != nullptr;
}

LayoutGround::Surface LayoutGround::urban(double x, double y, const RoadQuery& q, double b, bool detail) const {
  Surface s;
  const Road* road = q.road >= 0 ? &roads_.road(q.road) : nullptr;
  const double d = road != nullptr ? q.distance : kFar;
  const double rough = detail ? 2.0 * hash01(x, y, 0x31) - 1.0 : 0.0;
  const double tex = detail ? hash01(x, y, 0x32) : 0.5;
  if (road != nullptr && d <= road->curbOffset()) {
    // Cambered carriageway (2 % fall to the curb), potholes, millimetre roughness.
    s.height = b - 0.02 * std::min(d, road->half_width) + (detail ? pothole(x, y) + 0.006 * rough : 0.0);
    // Parking bays, not a continuous parking lane: elsewhere the strip is plain road.
    s.label = d <= road->half_width || std::fmod(q.s + 1000.0, 70.0) > 25.0 ? kRoad : kParking;
    s.reflectivity = static_cast<float>(0.09 + 0.08 * tex);
    // Markings are painted on some stretches only (KITTI labels hardly any: 0.005 % of points).
    const bool painted = std::fmod(q.s + 1000.0, 300.0) < 80.0;
    if (painted && d < 0.12 && std::fmod(q.s, 12.0) < 2.0) {
      s.label = kLaneMarking;
      s.reflectivity = 0.75F;
    }
    if (painted && road->lanes_per_direction >= 2 && std::fabs(d - 3.0) < 0.08 && std::fmod(q.s + 4.0, 12.0) < 2.0) {
      s.label = kLaneMarking;
      s.reflectivity = 0.75F;
    }
    return s;
  }
  const double curb = road != nullptr ? road->curbOffset() : 0.0;
  const double kerb_top = b - 0.02 * (road != nullptr ? road->half_width : 0.0) + 0.13;
  if (road != nullptr && d <= road->outerEdge()) {
    s.height = kerb_top + 0.01 * (d - curb) + 0.004 * rough;
    s.label = kSidewalk;
    s.reflectivity = static_cast<float>(0.20 + 0.10 * tex);
    if (d <= curb + road->verge) {  // grass strip between curb and sidewalk
      s.height += 0.03 + 0.015 * rough;
      s.label = kTerrain;
      s.reflectivity = static_cast<float>(0.30 + 0.15 * tex);
      s.grass = std::max(0.0, 0.07 + 0.05 * fractalNoise(x, y, 4.0, 2, seed_ ^ 0x36));
    }
    return s;
  }
  // Verge: lawns and gravel, rising gently, bumpy at the 5 m scale, with mowed grass.
  const double edge = road != nullptr ? road->outerEdge() : 0.0;
  const double away = road != nullptr ? d - edge : 30.0;
  const double lump = 0.25 * fractalNoise(x, y, 7.0, 2, seed_ ^ 0x33) * smoothstep(0.0, 2.0, away);
  // The road's camber/curb offset fades out before the end of the road's influence, so the ground is
  // continuous where chunks stop seeing the road.
  const double fade = 1.0 - smoothstep(12.0, 22.0, away);
  const double road_offset = road != nullptr ? (-0.02 * road->half_width + 0.01 * (edge - curb)) * fade : 0.0;
  s.height = b + 0.13 + road_offset + 0.02 * std::min(away, 10.0) + lump + 0.02 * rough;
  const double patch = fractalNoise(x, y, 25.0, 2, seed_ ^ 0x34);
  if (patch > 0.55) {
    s.label = kOtherGround;
    s.reflectivity = static_cast<float>(0.18 + 0.1 * tex);
  } else {
    s.label = kTerrain;
    s.reflectivity = static_cast<float>(0.30 + 0.15 * tex);
    s.grass = std::max(0.0, 0.06 + 0.05 * fractalNoise(x, y, 6.0, 2, seed_ ^ 0x35));
  }
  return s;
}

LayoutGround::Surface LayoutGround::highway(double x, double y, const RoadQuery& q, double b, bool detail) const {
  Surface s;
  const Road* road = q.road >= 0 ? &roads_.road(q.road) : nullptr;
  const double d = road != nullptr ? q.distance : kFar;
  const double rough = detail ? 2.0 * hash01(x, y, 0x41) - 1.0 : 0.0;
  const double tex = detail ? hash01(x, y, 0x42) : 0.5;
  const double median = 1.0;
  if (road != nullptr && d <= road->half_width + 2.5) {
    // Each carriageway falls 2.5 % outwards from the median; hard shoulders beyond the last lane.
    s.height = b - 0.025 * std::max(0.0, d - median) + (detail ? 0.5 * pothole(x, y) + 0.005 * rough : 0.0);
    s.label = d < median ? kOtherGround : kRoad;
    s.reflectivity = static_cast<float>(0.08 + 0.08 * tex);
    const double lane = std::fmod(d - median, 3.75);
    if (d > median && d < road->half_width && (lane < 0.15 && std::fmod(q.s, 18.0) < 3.0)) {
      s.label = kLaneMarking;
      s.reflectivity = 0.8F;
    }
    return s;
  }
  // Verges rise or fall as embankments, grassy, with drainage ditches.
  // Far from the road (no segment in reach) the verge is saturated: same height as 15 m out.
  const double edge = road != nullptr ? road->half_width + 2.5 : 14.75;
  const double away = road != nullptr ? d - edge : 40.0;
  const double bank = 0.3 * fractalNoise(x, y, 150.0, 1, seed_ ^ 0x43);
  const double ditch = -0.5 * std::exp(-std::pow((away - 3.0) / 1.2, 2.0));
  s.height = b - 0.025 * (edge - median) + ditch + bank * std::clamp(away - 5.0, 0.0, 10.0) +
             0.3 * fractalNoise(x, y, 9.0, 2, seed_ ^ 0x44) * smoothstep(1.0, 4.0, away) + 0.02 * rough;
  s.label = kTerrain;
  s.reflectivity = static_cast<float>(0.28 + 0.15 * tex);
  s.grass = std::max(0.0, 0.12 + 0.1 * fractalNoise(x, y, 8.0, 2, seed_ ^ 0x45));
  return s;
}

LayoutGround::Surface LayoutGround::offroad(double x, double y, const RoadQuery& q, double b, bool detail) const {
  Surface s;
  const Road* trail = q.road >= 0 ? &roads_.road(q.road) : nullptr;
  const double d = trail != nullptr ? q.distance : kFar;
  const double rough = detail ? 2.0 * hash01(x, y, 0x51) - 1.0 : 0.0;
  const double tex = detail ? hash01(x, y, 0x52) : 0.5;
  const double hummocks = 0.12 * fractalNoise(x, y, 3.0, 2, seed_ ^ 0x53);
  const double wet = fractalNoise(x, y, 14.0, 2, seed_ ^ 0x54);
  if (trail != nullptr && d <= trail->half_width) {
    // Two wheel ruts either side of the centre; mud and puddles collect in low, wet stretches.
    const double rut = -0.06 * std::exp(-std::pow((d - 0.85) / 0.22, 2.0));
    s.height = b + rut + 0.3 * hummocks * smoothstep(0.0, trail->half_width, d) + 0.012 * rough;
    if (wet > 0.62) {
      s.label = kPuddle;
      s.height = std::min(s.height, b - 0.03);
      s.height = b - 0.03 - 0.04 * smoothstep(0.62, 0.8, wet);
      s.reflectivity = 0.03F;
    } else if (wet > 0.45) {
      s.label = kMud;
      s.reflectivity = static_cast<float>(0.08 + 0.05 * tex);
    } else if (wet < -0.95) {
      s.label = kDirt;
      s.reflectivity = static_cast<float>(0.2 + 0.05 * tex);
    } else {
      s.label = kGrass;  // RELLIS-3D labels the worn, short-grass trail as grass
      s.reflectivity = static_cast<float>(0.25 + 0.1 * tex);
      s.grass = 0.04;
    }
    return s;
  }
  s.height = b + hummocks + 0.03 * rough;
  const double stones = fractalNoise(x, y, 30.0, 2, seed_ ^ 0x55);
  if (stones > 1.05) {
    s.label = kRubble;
    s.height += 0.08 * rough;
    s.reflectivity = static_cast<float>(0.22 + 0.1 * tex);
    return s;
  }
  s.label = kGrass;
  s.reflectivity = static_cast<float>(0.25 + 0.15 * tex);
  // Tall grass, lower close to the trail where it is trampled.
  const double meadow = 0.45 + 0.35 * fractalNoise(x, y, 18.0, 2, seed_ ^ 0x56);
  s.grass = std::max(0.05, meadow * smoothstep(0.0, 3.0, trail != nullptr ? d - trail->half_width : 10.0));
  return s;
}

LayoutGround::Surface LayoutGround::evaluate(double x, double y, const RoadQuery& q, bool detail) const {
  const double b = base(x, y, q);
  Surface s;
  switch (style_) {
    case GroundStyle::urban:
      s = urban(x, y, q, b, detail);
      break;
    case GroundStyle::highway:
      s = highway(x, y, q, b, detail);
      break;
    case GroundStyle::offroad:
      s = offroad(x, y, q, b, detail);
      break;
  }
  applyZone(x, y, b, detail, s);
  return s;
}

void LayoutGround::fillChunk(double x0, double y0, double cell, int n, float* heights, float* grass,
                             std::uint16_t* labels, float* reflectivity) const {
  const double size = cell * n;
  const auto segs = roads_.segmentsNear(x0, y0, x0 + size, y0 + size, kRoadInfluence);
  RoadQuery fallback;
  if (recorded_ && segs.empty()) fallback = roads_.nearest(x0 + 0.5 * size, y0 + 0.5 * size, 400.0);
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = x0 + i * cell;
      const double y = y0 + j * cell;
      const Surface s = evaluate(x, y, segs.empty() ? fallback : roads_.innermost(segs, x, y), true);
      heights[j * (n + 1) + i] = static_cast<float>(s.height);
      grass[j * (n + 1) + i] = static_cast<float>(s.grass);
      // A cell takes the class of its lower-left corner (an eighth of a metre off: far below what a
      // segmentation network resolves), which halves the cost of building the ground.
      if (i < n && j < n) {
        labels[j * n + i] = s.label;
        reflectivity[j * n + i] = std::clamp(s.reflectivity, 0.01F, 1.0F);
      }
    }
  }
}

}  // namespace swicp::sim
