// Highway scenario (SemanticKITTI ids): a long, gently curving dual carriageway with guard rails, verges
// and embankments, sparse structure, and dense traffic in both directions at different speeds.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "placement.hpp"

namespace swicp::sim::detail {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr std::uint16_t kBuilding = 50, kFence = 51, kOtherStructure = 52, kVegetation = 70, kTrunk = 71,
                        kTerrainObject = 99, kPole = 80, kSign = 81, kCar = 10, kMovingCar = 252, kMovingBus = 257,
                        kMovingTruck = 258, kMovingOther = 259;
constexpr double kMedian = 1.0;
constexpr double kLane = 3.75;
double laneCentre(int lane) { return kMedian + 0.5 * kLane + kLane * lane; }  // lane 0 = next to the median
}  // namespace

void highwayRoads(Builder& b) {
  std::vector<std::pair<double, double>> segs{{200.0, 0.0}};
  double total = 200.0;
  while (total < b.route_length) {
    const double len = b.rng.uniform(200.0, 700.0);
    const double radius = b.rng.uniform(700.0, 2500.0);
    segs.emplace_back(len, b.rng.chance(0.25) ? 0.0 : (b.rng.chance(0.5) ? 1.0 : -1.0) / radius);
    total += len;
  }
  Road r;
  r.path = pathFromSegments(segs, 80.0);
  r.half_width = kMedian + 3.0 * kLane;
  r.lanes_per_direction = 3;
  b.scene.ego_lateral = -laneCentre(1);
  b.scene.roads.add(std::move(r));
}

void highwayObjects(Builder& b) {
  const Road& r = b.scene.roads.road(0);
  const double len = r.path.length();
  const double edge = r.half_width + 2.5;
  // Median guard rails (both faces) with posts, and outer guard rails along most of the length.
  for (double side : {-1.0, 1.0}) {
    addRun(b, 0, 0.0, len, side * 0.55, 0.45, 0.35, 0.08, kFence, Material::solid, 0.0, 0.45, 4.0);
    for (double s = 0.0; s < len; s += 2.0) {
      const Eigen::Vector2d p = r.path.offsetPoint(s, side * 0.45);
      addCylinder(b, kFence, p, groundZ(b, p.x(), p.y()) - 0.1, 0.05, 0.85, 0.35);
    }
    double s = 0.0;
    while (s < len) {
      const double run = b.rng.uniform(100.0, 600.0);
      if (b.rng.chance(0.7)) {
        addRun(b, 0, s, std::min(len, s + run), side * (edge + 0.4), 0.4, 0.35, 0.08, kFence, Material::solid, 0.0,
               0.45, 4.0);
        for (double t = s; t < std::min(len, s + run); t += 2.0) {
          const Eigen::Vector2d p = r.path.offsetPoint(t, side * (edge + 0.5));
          addCylinder(b, kFence, p, groundZ(b, p.x(), p.y()) - 0.1, 0.05, 0.8, 0.35);
        }
      }
      s += run + b.rng.uniform(20.0, 150.0);
    }
    // Noise walls near settlements, hedgerows and tree lines on the embankments.
    s = b.rng.uniform(0.0, 300.0);
    while (s < len) {
      const double run = b.rng.uniform(80.0, 300.0);
      const double u = b.rng.uniform();
      if (u < 0.25) {
        addRun(b, 0, s, std::min(len, s + run), side * (edge + 5.0), -0.3, b.rng.uniform(3.0, 4.5), 0.25,
               kOtherStructure, Material::solid, 0.0, 0.3, 4.0);
      } else if (u < 0.85) {
        for (double t = s; t < std::min(len, s + run); t += b.rng.uniform(3.0, 7.0))
          addTree(b, kTrunk, kVegetation, r.path.offsetPoint(t, side * (edge + b.rng.uniform(6.0, 20.0))),
                  b.rng.uniform(0.9, 1.6));
        addRun(b, 0, s, std::min(len, s + run), side * (edge + b.rng.uniform(3.5, 6.0)), 0.0, b.rng.uniform(1.5, 3.5),
               b.rng.uniform(1.5, 3.0), kVegetation, Material::foliage, 0.35, 0.45, 3.0);
      } else if (u < 0.92) {
        addRun(b, 0, s, std::min(len, s + run), side * (edge + 12.0), 0.0, 1.6, 0.05, kFence, Material::porous, 0.6,
               0.3);
      }
      s += run + b.rng.uniform(20.0, 120.0);
    }
    // Occasional farm buildings or warehouses well off the road.
    for (double t = b.rng.uniform(100.0, 500.0); t < len; t += b.rng.uniform(300.0, 900.0)) {
      const Eigen::Vector2d c = r.path.offsetPoint(t, side * (edge + b.rng.uniform(30.0, 60.0)));
      const double yaw = r.path.at(t).heading + b.rng.normal(0.0, 0.2);
      addBox(b, kBuilding, c, yaw, groundZ(b, c.x(), c.y()) - 0.5, b.rng.uniform(8.0, 25.0), b.rng.uniform(6.0, 15.0),
             b.rng.uniform(3.0, 7.0), 0.3);
      if (b.rng.chance(0.5)) {
        const Eigen::Vector2d pc = c + Eigen::Vector2d(b.rng.normal(0, 6), b.rng.normal(0, 6));
        placeParts(agentShape(AgentKind::car, b.rng), kCar, b.instance(), pc.x(), pc.y(), groundZ(b, pc.x(), pc.y()),
                   yaw, b.statics);
      }
    }
  }
  // Lights on the median, large signs on gantry posts, emergency phones / marker posts.
  for (double s = 20.0; s < len; s += 50.0) {
    const Eigen::Vector2d p = r.path.offsetPoint(s, 0.0);
    const double z = groundZ(b, p.x(), p.y());
    addCylinder(b, kPole, p, z - 0.1, 0.12, 10.0, 0.35);
    for (double side : {-1.0, 1.0}) {
      const Eigen::Vector2d arm = r.path.offsetPoint(s, side * 1.2);
      addBox(b, kPole, arm, r.path.at(s).heading + 0.5 * kPi, z + 9.6, 1.2, 0.08, 0.08, 0.4);
    }
  }
  for (double s = b.rng.uniform(100.0, 400.0); s < len; s += b.rng.uniform(300.0, 700.0)) {
    const double side = b.rng.chance(0.7) ? -1.0 : 1.0;
    const Eigen::Vector2d p = r.path.offsetPoint(s, side * (edge + 1.5));
    const double z = groundZ(b, p.x(), p.y());
    addCylinder(b, kPole, p, z - 0.1, 0.15, 6.0, 0.35);
    addBox(b, kSign, r.path.offsetPoint(s, side * (edge - 1.0)), r.path.at(s).heading, z + 4.0, 0.05, 2.5, 1.2, 0.9);
  }
  for (double s = 0.0; s < len; s += 50.0)
    for (double side : {-1.0, 1.0}) {
      const Eigen::Vector2d p = r.path.offsetPoint(s + 25.0, side * (edge + 1.0));
      addBox(b, kTerrainObject, p, 0.0, groundZ(b, p.x(), p.y()), 0.06, 0.06, 0.55, 0.8);
    }
}

void highwayAgents(Builder& b) {
  Scene& sc = b.scene;
  const double duration = sc.duration();
  const double len = sc.roads.road(0).path.length();
  auto make = [&](double u, double& speed) {
    Agent a;
    AgentKind kind = AgentKind::car;
    a.label = kMovingCar;
    speed = b.rng.uniform(22.0, 34.0);
    if (u < 0.08) {
      kind = AgentKind::truck;
      a.label = kMovingTruck;
      speed = b.rng.uniform(22.0, 25.0);
    } else if (u < 0.09) {
      kind = AgentKind::bus;
      a.label = kMovingBus;
      speed = b.rng.uniform(23.0, 27.0);
    } else if (u < 0.13) {
      kind = AgentKind::van;
      a.label = kMovingOther;
    }
    a.parts = agentShape(kind, b.rng);
    a.instance = b.instance();
    return a;
  };
  // Same-direction traffic spread along the route: trucks in the right lane, fast cars on the left.
  const double horizon = sc.ego.arcLength(duration) + 600.0;
  for (double s = 10.0; s < std::min(len, horizon + 800.0); s += b.rng.uniform(25.0, 70.0)) {
    double v = 0.0;
    Agent a = make(b.rng.uniform(), v);
    // Never in the ego's lane (1): the ego does not brake for traffic.
    const int lane = a.label == kMovingTruck || a.label == kMovingBus ? 2 : (b.rng.chance(0.6) ? 0 : 2);
    a.lateral = -laneCentre(lane);
    a.speed = lane == 0 ? v + 2.0 : v;
    a.s0 = s - 0.5 * a.speed;
    a.wobble = b.rng.uniform(1.0, 4.0);
    sc.agents.push_back(a);
  }
  // A vehicle pacing the ego in the next lane for long stretches (the hard case).
  for (double t0 = 0.0; t0 < duration; t0 += b.rng.uniform(25.0, 50.0)) {
    double v = 0.0;
    Agent a = make(b.rng.uniform(), v);
    a.motion = AgentMotion::follow_ego;
    a.lateral = -laneCentre(b.rng.chance(0.5) ? 0 : 2);
    a.s0 = b.rng.uniform(-8.0, 10.0);
    a.wobble = b.rng.uniform(2.0, 6.0);
    a.wobble_period = b.rng.uniform(20.0, 40.0);
    a.t_begin = t0;
    a.t_end = t0 + b.rng.uniform(10.0, 25.0);
    sc.agents.push_back(a);
  }
  // Oncoming traffic on the other carriageway.
  for (double tm = 0.0; tm < duration + 10.0; tm += b.rng.uniform(0.6, 2.5)) {
    double v = 0.0;
    Agent a = make(b.rng.uniform(), v);
    a.direction = -1;
    a.speed = v;
    a.lateral = laneCentre(a.label == kMovingTruck ? 2 : b.rng.index(3));
    a.s0 = sc.ego.arcLength(tm) + a.speed * tm;
    sc.agents.push_back(a);
  }
}

}  // namespace swicp::sim::detail
