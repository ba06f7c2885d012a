// Off-road scenario (RELLIS-3D ids): hills, a winding trail with ruts, mud and puddles, tall grass,
// bushes and trees dominating the view, and few rigid structures (a building on a concrete pad, poles,
// barriers, logs, a fence), with a moving vehicle and people.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "placement.hpp"

namespace swicp::sim::detail {

namespace {
constexpr double kPi = std::numbers::pi;
// RELLIS-3D ids
constexpr std::uint16_t kTree = 4, kPole = 5, kWater = 6, kVehicle = 8, kObject = 9, kAsphalt = 10, kBuilding = 12,
                        kLog = 15, kPerson = 17, kFence = 18, kBush = 19, kConcrete = 23, kBarrier = 27, kRubble = 34;
}  // namespace

void offroadRoads(Builder& b) {
  // A wandering trail: curvature follows a smoothed random walk (radii down to ~15 m).
  std::vector<std::pair<double, double>> segs{{30.0, 0.0}};
  double total = 30.0;
  double k = 0.0;
  while (total < b.route_length) {
    const double len = b.rng.uniform(10.0, 35.0);
    k = std::clamp(0.6 * k + b.rng.normal(0.0, 0.025), -1.0 / 15.0, 1.0 / 15.0);
    segs.emplace_back(len, k);
    total += len;
  }
  Road trail;
  trail.path = pathFromSegments(segs, 8.0);
  trail.half_width = 1.6;
  b.scene.ego_lateral = 0.0;
  b.scene.roads.add(std::move(trail));
}

void offroadObjects(Builder& b) {
  Scene& sc = b.scene;
  const Road& trail = sc.roads.road(0);
  const double len = trail.path.length();
  // Vegetation: forest patches and scrub governed by a density field, on a jittered 3 m lattice.
  const double reach = 70.0;
  for (double s = 0.0; s < len; s += 3.0) {
    for (double lat = -reach; lat <= reach; lat += 3.0) {
      const Eigen::Vector2d p = trail.path.offsetPoint(s + b.rng.uniform(-1.5, 1.5), lat + b.rng.uniform(-1.5, 1.5));
      // Points of the lattice near a bend can be generated twice from both sides; the density test is
      // world-fixed so that only costs duplicates of the decision, not of objects.
      const RoadQuery q = sc.roads.nearest(p.x(), p.y(), 4.0);
      if (q.road >= 0 && q.distance < trail.half_width + 1.0) continue;
      const double forest = fractalNoise(p.x(), p.y(), 60.0, 2, sc.seed ^ 0xF0);
      const double scrub = fractalNoise(p.x(), p.y(), 25.0, 2, sc.seed ^ 0xF1);
      const double u = b.rng.uniform();
      if (forest > 0.35 && u < 0.035) {
        addTree(b, kTree, kTree, p, b.rng.uniform(1.0, 1.8));
      } else if (scrub > -0.3 && u < 0.26 + 0.3 * std::max(0.0, scrub)) {
        const double z = groundZ(b, p.x(), p.y());
        const double r = b.rng.uniform(0.5, 1.9);
        addFoliage(b, kBush, Eigen::Vector3d(p.x(), p.y(), z + 0.55 * r),
                   Eigen::Vector3d(r * b.rng.uniform(0.8, 1.4), r * b.rng.uniform(0.8, 1.4), 0.75 * r), 0.3,
                   b.rng.uniform(0.02, 0.08));
      } else if (u > 0.997) {
        const Eigen::Vector2d d = Eigen::Vector2d(std::cos(u * 1e4), std::sin(u * 1e4));
        addBox(b, kLog, p, std::atan2(d.y(), d.x()), groundZ(b, p.x(), p.y()) - 0.05, b.rng.uniform(1.5, 3.5), 0.22,
               0.2, 0.25);
      }
    }
  }
  // A compound every few hundred metres: building on a concrete pad, asphalt apron, rubble, poles,
  // jersey barriers, a fence, some crates; plus a pond.
  for (double s = b.rng.uniform(60.0, 150.0); s < len; s += b.rng.uniform(250.0, 500.0)) {
    const double side = b.rng.chance(0.5) ? 1.0 : -1.0;
    const double yaw = trail.path.at(s).heading;
    const Eigen::Vector2d pad = trail.path.offsetPoint(s, side * 16.0);
    const double pz = sc.ground->baseHeight(pad.x(), pad.y());
    sc.ground->addZone({pad, 11.0, kConcrete, 0.3F, true, pz + 0.05, 0.005});
    sc.ground->addZone({trail.path.offsetPoint(s + 14.0, side * 6.0), 5.0, kAsphalt, 0.12F, false, 0.0, 0.005});
    sc.ground->addZone({trail.path.offsetPoint(s - 18.0, side * 12.0), 2.5, kRubble, 0.25F, false, 0.0, 0.1});
    addBox(b, kBuilding, pad, yaw, pz - 0.3, b.rng.uniform(4.0, 7.0), b.rng.uniform(3.0, 5.0), b.rng.uniform(2.0, 3.5),
           0.3);
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d pp = trail.path.offsetPoint(s - 30.0 + 20.0 * i, side * 3.0);
      addCylinder(b, kPole, pp, groundZ(b, pp.x(), pp.y()) - 0.2, 0.12, b.rng.uniform(4.0, 8.0), 0.3);
    }
    addRun(b, 0, s - 25.0, s - 10.0, side * 2.6, 0.0, 0.8, 0.6, kBarrier, Material::solid, 0.0, 0.45, 2.0);
    addRun(b, 0, s + 5.0, s + 45.0, side * 30.0, 0.0, 1.4, 0.05, kFence, Material::porous, 0.5, 0.3, 2.5);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector2d c = pad + Eigen::Vector2d(b.rng.normal(0.0, 4.0), b.rng.normal(0.0, 4.0));
      addBox(b, kObject, c, b.rng.uniform(0.0, kPi), pz, 0.4, 0.4, 0.4, 0.35);
    }
    const Eigen::Vector2d pond = trail.path.offsetPoint(s + 60.0, -side * 20.0);
    sc.ground->addZone(
        {pond, b.rng.uniform(5.0, 9.0), kWater, 0.02F, true, sc.ground->baseHeight(pond.x(), pond.y()) - 0.2, 0.0});
    // People standing around the compound.
    const Eigen::Vector2d pp = pad + Eigen::Vector2d(b.rng.normal(0.0, 5.0), b.rng.normal(0.0, 5.0));
    placeParts(agentShape(AgentKind::person, b.rng), kPerson, 0, pp.x(), pp.y(), groundZ(b, pp.x(), pp.y()),
               b.rng.uniform(0.0, 2.0 * kPi), b.statics);
  }
}

void offroadAgents(Builder& b) {
  Scene& sc = b.scene;
  const double duration = sc.duration();
  const double len = sc.roads.road(0).path.length();
  // People walking on and beside the trail; some walk ahead of the robot for a long time.
  for (double s = 15.0; s < std::min(len, sc.ego.arcLength(duration) + 60.0); s += b.rng.uniform(30.0, 80.0)) {
    Agent p;
    p.parts = agentShape(AgentKind::person, b.rng);
    p.label = kPerson;
    p.lateral = b.rng.uniform(-2.5, 2.5);
    if (std::fabs(p.lateral) < 1.2) p.lateral = std::copysign(1.3, p.lateral);
    if (b.rng.chance(0.3)) {
      p.motion = AgentMotion::follow_ego;
      p.s0 = b.rng.uniform(6.0, 15.0);
      p.wobble = 2.0;
      p.t_end = b.rng.uniform(15.0, 40.0) + timeAtArc(sc.ego, s);
      p.t_begin = timeAtArc(sc.ego, s);
    } else {
      p.direction = b.rng.chance(0.5) ? 1 : -1;
      p.speed = b.rng.uniform(0.8, 1.5);
      p.s0 = s;
    }
    sc.agents.push_back(p);
  }
  // A vehicle: sometimes ahead on the trail, sometimes oncoming (passing the robot with an offset).
  for (double tm = b.rng.uniform(5.0, 20.0); tm < duration + 5.0; tm += b.rng.uniform(30.0, 70.0)) {
    Agent v;
    v.parts = agentShape(AgentKind::offroad_vehicle, b.rng);
    v.label = kVehicle;
    if (b.rng.chance(0.5)) {
      v.motion = AgentMotion::follow_ego;
      v.s0 = b.rng.uniform(10.0, 20.0);
      v.wobble = 3.0;
      v.t_begin = tm;
      v.t_end = tm + b.rng.uniform(15.0, 35.0);
    } else {
      v.direction = -1;
      v.speed = b.rng.uniform(3.0, 6.0);
      v.lateral = 2.6;
      v.s0 = sc.ego.arcLength(tm) + v.speed * tm;
    }
    sc.agents.push_back(v);
  }
}

}  // namespace swicp::sim::detail
