// Carried platforms in the car scenarios: where a person or a legged robot walks (right-hand sidewalk in
// town, trail centre off-road, hard shoulder on the highway), and keeping that walkway free: the
// scenarios place street furniture, trees and traffic without knowing about a walker, so anything that
// would stand in its way or drive through it at some instant is taken out of the scene.
#include <algorithm>
#include <cmath>
#include <map>

#include "swicp/sim/scene.hpp"

namespace swicp::sim::detail {

namespace {

constexpr double kTrackStep = 0.05;  // s between walker positions checked against agents and objects

double walkLateral(const Scene& sc) {
  const Road& road = sc.roads.road(0);
  if (sc.scenario == "offroad") return 0.0;  // on the trail, between the ruts
  // The hard shoulder: 1.25 m beyond the outer lane's edge, 1.2 m inside the guard rail posts.
  if (sc.scenario == "highway") return -(road.half_width + 1.25);
  // Urban: the middle of the right-hand sidewalk (beyond parking bays and the grass verge).
  return -(road.curbOffset() + road.verge + 0.5 * road.sidewalk);
}

/// Body clearance the walker needs (m around the track): a person with a scanner in front, a
/// quadruped of ~1 x 0.5 m turning on the spot.
double bodyClearance(Platform platform) { return platform == Platform::legged ? 0.6 : 0.5; }

struct TrackPoint {
  Eigen::Vector2d xy;
  double foot_z;    // ground under the walker
  double sensor_z;  // top of what must stay free
};

std::vector<TrackPoint> walkerTrack(const Scene& sc) {
  std::vector<TrackPoint> track;
  const double end = sc.duration() + sc.sensor.period + kTrackStep;
  for (double t = 0.0; t <= end; t += kTrackStep) {
    const Eigen::Vector3d p = sc.ego.pose(t).translation();
    track.push_back({p.head<2>(), sc.ground->surfaceHeight(p.x(), p.y()), p.z()});
  }
  return track;
}

/// Horizontal distance from `p` to the footprint of a primitive (a lower bound for ellipsoids).
double footprintDistance(const Primitive& prim, const Eigen::Vector2d& p) {
  const double dx = p.x() - prim.center.x();
  const double dy = p.y() - prim.center.y();
  switch (prim.shape) {
    case Shape::box: {
      const double lx = prim.cos_yaw * dx + prim.sin_yaw * dy;
      const double ly = -prim.sin_yaw * dx + prim.cos_yaw * dy;
      return std::hypot(std::max(std::fabs(lx) - prim.half.x(), 0.0), std::max(std::fabs(ly) - prim.half.y(), 0.0));
    }
    case Shape::cylinder:
      return std::max(0.0, std::hypot(dx, dy) - prim.half.x());
    case Shape::ellipsoid: {
      // q * ellipse contains ellipse + disc((q - 1) * smaller radius): a conservative distance.
      const double q = std::hypot(dx / prim.half.x(), dy / prim.half.y());
      return std::max(0.0, (q - 1.0) * std::min(prim.half.x(), prim.half.y()));
    }
  }
  return 0.0;
}

class TrackIndex {
 public:
  explicit TrackIndex(const std::vector<TrackPoint>& track) : track_(track) {
    for (std::size_t i = 0; i < track.size(); ++i) cells_[key(track[i].xy.x(), track[i].xy.y())].push_back(i);
  }
  /// True when the primitive comes within `clearance` of the walker's body at some track point.
  [[nodiscard]] bool blocks(const Primitive& prim, double clearance) const {
    const double reach = prim.boundingRadius() + clearance + prim.sway;
    const auto [x0, y0] = key(prim.center.x() - reach, prim.center.y() - reach);
    const auto [x1, y1] = key(prim.center.x() + reach, prim.center.y() + reach);
    for (int ix = x0; ix <= x1; ++ix) {
      for (int iy = y0; iy <= y1; ++iy) {
        const auto it = cells_.find({ix, iy});
        if (it == cells_.end()) continue;
        for (const std::size_t i : it->second) {
          const TrackPoint& tp = track_[i];
          const double bottom = prim.center.z() - prim.half.z();
          const double top = prim.center.z() + prim.half.z();
          // Below the shins (curb-like) or above the sensor's head room: the walker passes.
          if (top < tp.foot_z + 0.15 || bottom > tp.sensor_z + 0.35) continue;
          if (footprintDistance(prim, tp.xy) < clearance + prim.sway) return true;
        }
      }
    }
    return false;
  }

 private:
  static constexpr double kCell = 4.0;
  static std::pair<int, int> key(double x, double y) {
    return {static_cast<int>(std::floor(x / kCell)), static_cast<int>(std::floor(y / kCell))};
  }
  const std::vector<TrackPoint>& track_;
  std::map<std::pair<int, int>, std::vector<std::size_t>> cells_;
};

void clearStatics(Builder& b, const std::vector<TrackPoint>& track, double clearance) {
  const TrackIndex index(track);
  std::vector<std::uint8_t> remove(b.statics.size(), 0);
  std::vector<Eigen::Vector2f> removed_centres;
  std::vector<std::uint16_t> removed_instances;
  for (std::size_t i = 0; i < b.statics.size(); ++i) {
    if (!index.blocks(b.statics[i], clearance)) continue;
    remove[i] = 1;
    removed_centres.push_back(b.statics[i].center.head<2>());
    if (b.statics[i].instance != 0) removed_instances.push_back(b.statics[i].instance);
  }
  // Parts of the same object go too, so no crown floats over a removed trunk and no lamp arm over a
  // removed pole (objects are built from parts stacked within a metre of each other).
  for (std::size_t i = 0; i < b.statics.size(); ++i) {
    if (remove[i] != 0) continue;
    const Primitive& p = b.statics[i];
    const bool same_instance = p.instance != 0 && std::find(removed_instances.begin(), removed_instances.end(),
                                                            p.instance) != removed_instances.end();
    const bool stacked = std::any_of(removed_centres.begin(), removed_centres.end(), [&](const Eigen::Vector2f& c) {
      return (c - p.center.head<2>()).squaredNorm() < 1.0F;
    });
    if (same_instance || stacked) remove[i] = 2;
  }
  std::vector<Primitive> kept;
  kept.reserve(b.statics.size());
  for (std::size_t i = 0; i < b.statics.size(); ++i)
    if (remove[i] == 0) kept.push_back(b.statics[i]);
  b.statics = std::move(kept);
}

struct AgentExtent {
  double half_length = 0.0;
  double half_width = 0.0;
};

AgentExtent extentOf(const Agent& a) {
  AgentExtent e;
  for (const auto& part : a.parts) {
    e.half_length = std::max(e.half_length, static_cast<double>(std::fabs(part.offset.x()) + part.half.x()));
    e.half_width = std::max(e.half_width, static_cast<double>(std::fabs(part.offset.y()) + part.half.y()));
  }
  return e;
}

bool agentMeetsWalker(const Scene& sc, const Agent& a, double clearance) {
  const AgentExtent e = extentOf(a);
  const double end = sc.duration() + sc.sensor.period + kTrackStep;
  const double reach = e.half_length + e.half_width + clearance;
  for (double t = std::max(0.0, a.t_begin); t <= std::min(end, a.t_end); t += kTrackStep) {
    Eigen::Vector2d xy;
    double yaw = 0.0;
    if (!agentPlacement(a, sc.roads, t, sc.ego.arcLength(t), xy, yaw)) continue;
    const Eigen::Vector2d d = sc.ego.pose(t).translation().head<2>() - xy;
    if (d.squaredNorm() > reach * reach) continue;
    const double lx = std::cos(yaw) * d.x() + std::sin(yaw) * d.y();
    const double ly = -std::sin(yaw) * d.x() + std::cos(yaw) * d.y();
    if (std::fabs(lx) < e.half_length + clearance && std::fabs(ly) < e.half_width + clearance) return true;
  }
  return false;
}

}  // namespace

void carriedEgo(Builder& b, double duration) {
  Scene& sc = b.scene;
  const WalkLine line = offsetWalkLine(sc.roads.road(0).path, walkLateral(sc));
  const LayoutGround& ground = *sc.ground;
  sc.ego = carriedMotion(
      sc.platform, line, 30.0, duration, [&ground](double x, double y) { return ground.surfaceHeight(x, y); }, sc.seed);
  sc.sensor.mount_height = static_cast<float>(gaitParameters(sc.platform, sc.seed).mount_height);
  // The carrier's own body below the sensor hides rays as the car's roof does.
  if (sc.platform == Platform::handheld) {
    sc.sensor.blind_min = {-0.6F, -0.35F, -2.0F};  // the person holding it, behind and below
    sc.sensor.blind_max = {0.15F, 0.35F, -0.25F};
  } else {
    sc.sensor.blind_min = {-0.55F, -0.3F, -0.9F};  // the robot's body and legs
    sc.sensor.blind_max = {0.55F, 0.3F, -0.08F};
  }
}

void clearWalkway(Builder& b) {
  Scene& sc = b.scene;
  const double clearance = bodyClearance(sc.platform);
  clearStatics(b, walkerTrack(sc), clearance);
  std::vector<Agent> kept;
  for (auto& a : sc.agents)
    if (!agentMeetsWalker(sc, a, clearance)) kept.push_back(std::move(a));
  sc.agents = std::move(kept);
}

}  // namespace swicp::sim::detail
