// Urban scenario (SemanticKITTI ids): a street with turns and junctions, side streets, buildings with
// facade relief and gaps, sidewalks, trees, hedges, fences, poles, signs, parked vehicles, and traffic.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "placement.hpp"

namespace swicp::sim::detail {

namespace {
constexpr double kPi = std::numbers::pi;
// SemanticKITTI ids
constexpr std::uint16_t kCar = 10, kBicycle = 11, kBus = 13, kMotorcycle = 15, kTruck = 18, kOtherVehicle = 20,
                        kPerson = 30, kBuilding = 50, kFence = 51, kOtherStructure = 52, kVegetation = 70, kTrunk = 71,
                        kPole = 80, kSign = 81, kOtherObject = 99, kMovingCar = 252, kMovingBicyclist = 253,
                        kMovingPerson = 254, kMovingMotorcyclist = 255, kMovingBus = 257, kMovingTruck = 258,
                        kMovingOther = 259;

Road sideStreet(const Eigen::Vector2d& centre, double z, double heading, double half_length, Rng& rng) {
  const Eigen::Vector2d f(std::cos(heading), std::sin(heading));
  Road r;
  r.path = Path2D::fromPolyline({centre - half_length * f, centre + half_length * f}, {z, z});
  r.half_width = rng.uniform(3.0, 3.7);
  r.parking = rng.chance(0.5) ? 2.0 : 0.0;
  r.verge = rng.chance(0.5) ? rng.uniform(1.0, 2.5) : 0.0;
  r.sidewalk = rng.uniform(1.8, 3.0);
  return r;
}

// A side street of a recorded drive is flat at its junction's height. Where it reaches the drive again
// elsewhere at another height, the ground there takes the street's height, under or beside the ego.
// On KITTI 10, frames 819-820 saw road and parking within 3 m of the sensor and frame 821's scan came
// out empty; with this check alone all 1201 frames simulate. On 06 the sensor stood 0.78 m too low at
// frame 330. Steps up to this height are kept (a kerb-like seam at a level crossing).
constexpr double kMaxCrossingStep = 0.3;  // m

bool meetsTheDriveAtAnotherHeight(const Road& street, double junction_s, const Road& drive) {
  const Eigen::Vector2d a = street.path.points().front();
  const Eigen::Vector2d ab = street.path.points().back() - a;
  const double z = street.path.at(0.0).z;
  // Where the drive runs onto the street's carriageway or comes within 3 m of it (the ground the
  // sensor stands on and sees right around it) ...
  const double reach = street.curbOffset() + 3.0;
  // ... other than where it crosses the street at the junction.
  const double junction = street.outerEdge() + drive.outerEdge() + 5.0;
  for (double s = 0.0; s <= drive.path.length(); s += 1.0) {
    if (std::abs(s - junction_s) < junction) continue;
    const PathSample p = drive.path.at(s);
    const double f = std::clamp((p.position - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    if ((a + f * ab - p.position).norm() < reach && std::abs(p.z - z) > kMaxCrossingStep) return true;
  }
  return false;
}

// The bits of a building facing the street: pilasters, balconies and shop fronts that break the plane.
void facadeRelief(Builder& b, const Eigen::Vector2d& front_mid, const Eigen::Vector2d& along,
                  const Eigen::Vector2d& out, double half_len, double z, double height, double yaw) {
  const int floors = std::max(1, static_cast<int>(height / 3.0));
  const double spacing = b.rng.uniform(3.0, 5.0);
  const bool balconies = b.rng.chance(0.5);
  for (double u = -half_len + spacing * 0.5; u < half_len - 0.5; u += spacing) {
    const double depth = b.rng.uniform(0.15, 0.5);
    const Eigen::Vector2d base = front_mid + u * along + 0.5 * depth * out;
    if (balconies) {
      for (int f = 1; f < floors; ++f)
        addBox(b, kBuilding, base, yaw, z + 3.0 * f - 0.1, b.rng.uniform(0.6, 1.4), 0.5 * depth + 0.3, 0.5, 0.25);
    } else {
      addBox(b, kBuilding, base, yaw, z - 0.3, b.rng.uniform(0.25, 0.5), 0.5 * depth, 0.5 * height + 0.15, 0.3);
    }
  }
}

bool addBuilding(Builder& b, int road, double s, double side, double length, double setback) {
  const Road& r = b.scene.roads.road(road);
  const double depth = b.rng.uniform(8.0, 16.0);
  const double height = b.rng.chance(0.2) ? b.rng.uniform(12.0, 20.0) : b.rng.uniform(5.0, 11.0);
  const double lateral = side * (r.outerEdge() + setback + 0.5 * depth);
  const Eigen::Vector2d c = r.path.offsetPoint(s, lateral);
  const double yaw = r.path.at(s).heading;
  if (!footprintClear(b, c, yaw, 0.5 * length, 0.5 * depth, 0.8)) return false;
  const double z = groundZ(b, c.x(), c.y()) - 0.6;  // sunk so sloping ground never shows a gap
  addBox(b, kBuilding, c, yaw, z, 0.5 * length, 0.5 * depth, 0.5 * height + 0.3, b.rng.uniform(0.15, 0.4));
  const Eigen::Vector2d along(std::cos(yaw), std::sin(yaw));
  const Eigen::Vector2d out = -side * Eigen::Vector2d(-along.y(), along.x());
  facadeRelief(b, c + (0.5 * depth) * out, along, out, 0.5 * length, z + 0.6, height, yaw);
  if (b.rng.chance(0.3))  // a low annex or garage beside the house
    addBox(b, b.rng.chance(0.5) ? kBuilding : kOtherStructure, c + (0.5 * length + 2.0) * along, yaw, z, 1.5,
           0.3 * depth, 1.6, 0.3);
  return true;
}

void addStreetLight(Builder& b, const Eigen::Vector2d& p, double yaw_to_road) {
  const double z = groundZ(b, p.x(), p.y());
  const double h = b.rng.uniform(5.5, 8.5);
  addCylinder(b, kPole, p, z - 0.1, b.rng.uniform(0.07, 0.12), h, 0.35);
  const Eigen::Vector2d arm = p + 0.9 * Eigen::Vector2d(std::cos(yaw_to_road), std::sin(yaw_to_road));
  addBox(b, kPole, arm, yaw_to_road, z + h - 0.3, 0.9, 0.08, 0.08, 0.4);
}

void addSign(Builder& b, const Eigen::Vector2d& p, double yaw) {
  const double z = groundZ(b, p.x(), p.y());
  const double h = b.rng.uniform(2.2, 3.0);
  addCylinder(b, kPole, p, z - 0.1, 0.04, h, 0.35);
  // Plates are retro-reflective: the brightest returns of a KITTI scan.
  addBox(b, kSign, p, yaw, z + h - 0.2, 0.02, b.rng.uniform(0.3, 0.45), b.rng.uniform(0.3, 0.45), 0.95);
}

void addParked(Builder& b, int road, double s, double lateral, double yaw_flip) {
  const Road& r = b.scene.roads.road(road);
  const double u = b.rng.uniform();
  AgentKind kind = AgentKind::car;
  std::uint16_t label = kCar;
  if (u < 0.04) {
    kind = AgentKind::truck;
    label = kTruck;
  } else if (u < 0.08) {
    kind = AgentKind::van;
    label = kOtherVehicle;
  } else if (u < 0.085) {
    kind = AgentKind::bus;
    label = kBus;
  }
  const auto parts = agentShape(kind, b.rng);
  const Eigen::Vector2d p = r.path.offsetPoint(s, lateral + b.rng.normal(0.0, 0.1));
  const double yaw = r.path.at(s).heading + yaw_flip + b.rng.normal(0.0, 0.03);
  placeParts(parts, label, b.instance(), p.x(), p.y(), groundZ(b, p.x(), p.y()), yaw, b.statics);
}

void addStreetFurniture(Builder& b, const Eigen::Vector2d& p, double yaw) {
  const double z = groundZ(b, p.x(), p.y());
  const double u = b.rng.uniform();
  if (u < 0.45) {  // bins, boxes, benches, bollards
    addBox(b, kOtherObject, p, yaw, z, b.rng.uniform(0.2, 0.8), b.rng.uniform(0.2, 0.4), b.rng.uniform(0.3, 0.6), 0.3);
  } else if (u < 0.6) {  // a bus shelter or kiosk
    addBox(b, kOtherStructure, p, yaw, z, 1.6, 0.7, 1.2, 0.35);
  } else if (u < 0.75) {
    placeParts(agentShape(AgentKind::person, b.rng), kPerson, b.instance(), p.x(), p.y(), z,
               yaw + b.rng.uniform(0, 6.28), b.statics);
  } else if (u < 0.9) {  // parked bicycle
    addBox(b, kBicycle, p, yaw, z + 0.05, 0.85, 0.05, 0.45, 0.3).instance = b.instance();
  } else {
    const std::vector<AgentPart> bike{agentShape(AgentKind::motorcyclist, b.rng).front()};  // without rider
    placeParts(bike, kMotorcycle, b.instance(), p.x(), p.y(), z, yaw, b.statics);
  }
}

// One side of one road: sections of row houses, detached houses behind hedges and fences, or green.
void lineSide(Builder& b, int road, double side) {
  const Road& r = b.scene.roads.road(road);
  const double len = r.path.length();
  double s = 2.0;
  while (s < len - 2.0) {
    const double section = b.rng.uniform(40.0, 120.0);
    const double end = std::min(len - 2.0, s + section);
    const double u = b.rng.uniform();
    const double prop = r.outerEdge() + b.rng.uniform(0.3, 0.8);  // property line
    if (u < 0.4) {                                                // row houses close to the sidewalk, small gaps
      double t = s;
      while (t < end) {
        const double l = b.rng.uniform(9.0, 25.0);
        addBuilding(b, road, t + 0.5 * l, side, l, b.rng.uniform(0.5, 2.5));
        t += l + (b.rng.chance(0.4) ? b.rng.uniform(2.0, 6.0) : 0.3);
      }
    } else if (u < 0.75) {                   // detached houses behind a hedge or fence, trees in the front gardens
      const bool hedge = b.rng.chance(0.5);  // SemanticKITTI's suburbs have many fences (7 % of points)
      if (hedge)
        addRun(b, road, s, end, side * (prop + 0.5), 0.0, b.rng.uniform(1.4, 3.0), b.rng.uniform(0.8, 1.5), kVegetation,
               Material::foliage, 0.3, 0.45);
      else
        addRun(b, road, s, end, side * prop, 0.0, b.rng.uniform(1.0, 2.0), 0.06, kFence,
               b.rng.chance(0.5) ? Material::porous : Material::solid, 0.45, 0.3);
      double t = s;
      while (t < end) {
        const double l = b.rng.uniform(9.0, 18.0);
        addBuilding(b, road, t + 0.5 * l, side, l, b.rng.uniform(3.0, 7.0));
        if (b.rng.chance(0.8))
          addTree(b, kTrunk, kVegetation, r.path.offsetPoint(t + 0.5 * l, side * (prop + 2.5)),
                  b.rng.uniform(0.9, 1.4));
        t += l + b.rng.uniform(4.0, 12.0);
      }
    } else {  // green: lawn, shrubs and trees; sometimes a fence along a yard or a sports ground
      if (b.rng.chance(0.85))
        addRun(b, road, s, end, side * (prop + 0.5), 0.0, b.rng.uniform(1.2, 2.8), b.rng.uniform(0.8, 1.5), kVegetation,
               Material::foliage, 0.3, 0.45);
      for (double t = s; t < end; t += b.rng.uniform(2.5, 6.0)) {
        const Eigen::Vector2d p = r.path.offsetPoint(t, side * (prop + b.rng.uniform(2.0, 14.0)));
        if (b.scene.roads.clearance(p.x(), p.y()) < 2.0) continue;
        if (b.rng.chance(0.5)) {
          addTree(b, kTrunk, kVegetation, p, b.rng.uniform(0.9, 1.5));
        } else {
          const double z = groundZ(b, p.x(), p.y());
          const double rr = b.rng.uniform(0.6, 1.8);
          addFoliage(b, kVegetation, Eigen::Vector3d(p.x(), p.y(), z + 0.6 * rr), Eigen::Vector3d(rr, rr, 0.8 * rr),
                     0.3, 0.03);
        }
      }
      if (b.rng.chance(0.5))
        addRun(b, road, s, end, side * (prop + 15.0), 0.0, b.rng.uniform(1.5, 2.5), 0.05, kFence, Material::porous,
               0.55, 0.3);
    }
    s = end + b.rng.uniform(0.0, 5.0);
  }
  // Along the sidewalk: street trees, lights, signs, furniture; parked vehicles in the parking strip.
  const double curb = r.curbOffset();
  for (double t = b.rng.uniform(0.0, 10.0); t < len; t += b.rng.uniform(8.0, 14.0))
    if (b.rng.chance(0.9)) {
      const Eigen::Vector2d p = r.path.offsetPoint(t, side * (curb + std::max(0.8, 0.5 * r.verge)));
      if (b.scene.roads.clearance(p.x(), p.y()) > -r.sidewalk && b.scene.roads.nearest(p.x(), p.y(), 20).road == road)
        addTree(b, kTrunk, kVegetation, p, b.rng.uniform(0.9, 1.4));
    }
  for (double t = b.rng.uniform(0.0, 20.0); t < len; t += b.rng.uniform(24.0, 36.0)) {
    const Eigen::Vector2d p = r.path.offsetPoint(t, side * (curb + 0.45));
    if (b.scene.roads.nearest(p.x(), p.y(), 20).road != road) continue;
    addStreetLight(b, p, r.path.at(t).heading + side * -0.5 * kPi);
    if (b.rng.chance(0.3)) addSign(b, r.path.offsetPoint(t + 3.0, side * (curb + 0.4)), r.path.at(t).heading);
  }
  for (double t = b.rng.uniform(0.0, 15.0); t < len; t += b.rng.uniform(8.0, 25.0)) {
    const Eigen::Vector2d p = r.path.offsetPoint(t, side * (r.outerEdge() - 0.6));
    if (b.scene.roads.nearest(p.x(), p.y(), 20).road == road) addStreetFurniture(b, p, r.path.at(t).heading);
  }
  if (r.parking > 0.0) {
    for (double t = 5.0; t < len - 5.0;) {
      const Eigen::Vector2d p = r.path.offsetPoint(t, side * (r.half_width + 0.5 * r.parking));
      const bool own = b.scene.roads.nearest(p.x(), p.y(), 20).road == road;
      if (own && b.rng.chance(0.4))
        addParked(b, road, t, side * (r.half_width + 0.5 * r.parking), side > 0 ? kPi : 0.0);
      t += b.rng.uniform(5.5, 7.5) + (b.rng.chance(0.1) ? b.rng.uniform(5.0, 25.0) : 0.0);
    }
  }
}

}  // namespace

void urbanRoads(Builder& b) {
  Scene& sc = b.scene;
  struct Junction {
    Eigen::Vector2d centre;
    double heading;  // of the crossing street
    double z;
    double s;  // arc length of the junction along the main road
  };
  std::vector<Junction> junctions;
  if (!b.recorded) {
    std::vector<std::pair<double, double>> segs{{60.0, 0.0}};
    double total = 60.0;
    std::vector<double> junction_s;
    while (total < b.route_length) {
      const double straight = b.rng.uniform(70.0, 200.0);
      segs.emplace_back(straight, 0.0);
      total += straight;
      const double u = b.rng.uniform();
      if (u < 0.45) {
        const double radius = b.rng.uniform(13.0, 20.0);
        const double k = (b.rng.chance(0.5) ? 1.0 : -1.0) / radius;
        segs.emplace_back(0.5 * kPi * radius, k);
        junction_s.push_back(total + 0.25 * kPi * radius);
        total += 0.5 * kPi * radius;
      } else if (u < 0.75) {
        const double radius = b.rng.uniform(60.0, 150.0);
        const double angle = b.rng.uniform(0.17, 0.6);
        segs.emplace_back(angle * radius, (b.rng.chance(0.5) ? 1.0 : -1.0) / radius);
        total += angle * radius;
      } else {
        junction_s.push_back(total - 0.5 * straight);
      }
    }
    Road main;
    main.path = pathFromSegments(segs, 8.0);
    // Most KITTI driving is on residential streets (one lane each way, parked cars both sides); some
    // seeds get a four-lane arterial, where a companion car can pace the ego in the next lane.
    if (b.rng.chance(0.35)) {
      main.half_width = 6.0;
      main.verge = 1.3;
      main.sidewalk = 3.5;
      main.lanes_per_direction = 2;
      sc.ego_lateral = -4.5;  // outer of the two 3 m lanes in the direction of travel
    } else {
      main.half_width = 3.5;
      main.verge = b.rng.chance(0.5) ? b.rng.uniform(0.8, 2.0) : 0.0;
      main.sidewalk = b.rng.uniform(2.5, 3.5);
      main.lanes_per_direction = 1;
      sc.ego_lateral = -1.75;
    }
    main.parking = 2.0;
    for (double js : junction_s) {
      const PathSample ps = main.path.at(js);
      junctions.push_back({ps.position, ps.heading + 0.5 * kPi, 0.0, js});
      if (b.rng.chance(0.3)) b.stops.push_back(js - 14.0);
    }
    sc.roads.add(std::move(main));
  } else {
    const Path2D& route = sc.roads.road(0).path;
    for (double s = 80.0; s < route.length() - 40.0; s += b.rng.uniform(90.0, 200.0)) {
      const PathSample ps = route.at(s);
      junctions.push_back({ps.position, ps.heading + 0.5 * kPi, ps.z, s});
    }
  }
  for (const auto& j : junctions) {
    // Drawn before the check, so the streets kept are the ones drawn without it.
    Road street = sideStreet(j.centre, j.z, j.heading, b.rng.uniform(50.0, 80.0), b.rng);
    if (b.recorded && meetsTheDriveAtAnotherHeight(street, j.s, sc.roads.road(0))) continue;
    sc.roads.add(std::move(street));
  }
}

void urbanObjects(Builder& b) {
  const int roads = static_cast<int>(b.scene.roads.roads().size());
  for (int r = 0; r < roads; ++r) {
    lineSide(b, r, 1.0);
    lineSide(b, r, -1.0);
  }
}

void urbanAgents(Builder& b) {
  Scene& sc = b.scene;
  const double duration = sc.duration();
  const double mult = b.dynamic_stress ? 4.0 : 1.0;
  const Road& main = sc.roads.road(0);
  const double lane = sc.roads.road(0).lanes_per_direction >= 2 ? 3.0 : 3.5;
  auto make = [&](AgentKind kind, std::uint16_t label) {
    Agent a;
    a.parts = agentShape(kind, b.rng);
    a.label = label;
    a.instance = b.instance();
    return a;
  };
  // A leader ahead in the ego lane and a companion in the next lane, for long stretches.
  for (double t0 = 0.0; t0 < duration; t0 += b.rng.uniform(40.0, 80.0) / mult) {
    Agent lead = make(b.rng.chance(0.85) ? AgentKind::car : AgentKind::van, kMovingCar);
    if (lead.parts.size() == 1) lead.label = kMovingOther;
    lead.motion = AgentMotion::follow_ego;
    lead.lateral = sc.ego_lateral;
    lead.s0 = b.rng.uniform(12.0, 25.0);
    lead.wobble = b.rng.uniform(2.0, 6.0);
    lead.wobble_period = b.rng.uniform(15.0, 30.0);
    lead.t_begin = t0;
    lead.t_end = t0 + b.rng.uniform(15.0, 40.0);
    sc.agents.push_back(lead);
    if (main.lanes_per_direction >= 2 && b.rng.chance(b.dynamic_stress ? 0.9 : 0.25)) {
      Agent side = make(b.rng.chance(0.95) ? AgentKind::car : AgentKind::truck, kMovingCar);
      if (side.parts.size() == 3 && side.parts[0].half.x() > 0.85F && side.parts[1].half.z() > 1.0F)
        side.label = kMovingTruck;
      side.motion = AgentMotion::follow_ego;
      side.lateral = sc.ego_lateral + lane;
      side.s0 = b.rng.uniform(-6.0, 8.0);
      side.wobble = b.rng.uniform(2.0, 5.0);
      side.wobble_period = b.rng.uniform(20.0, 40.0);
      side.t_begin = t0 + b.rng.uniform(0.0, 10.0);
      side.t_end = side.t_begin + b.rng.uniform(10.0, 30.0);
      sc.agents.push_back(side);
    }
  }
  // Oncoming traffic meeting the ego at random times, some heavy vehicles among it.
  const double len = main.path.length();
  for (double tm = b.rng.uniform(0.0, 5.0); tm < duration + 10.0; tm += b.rng.uniform(3.0, 9.0) / mult) {
    const double u = b.rng.uniform();
    Agent a = u < 0.8    ? make(AgentKind::car, kMovingCar)
              : u < 0.88 ? make(AgentKind::truck, kMovingTruck)
              : u < 0.93 ? make(AgentKind::bus, kMovingBus)
              : u < 0.97 ? make(AgentKind::van, kMovingOther)
                         : make(AgentKind::motorcyclist, kMovingMotorcyclist);
    a.direction = -1;
    a.speed = b.rng.uniform(7.0, 13.0);
    a.lateral = main.lanes_per_direction >= 2 ? (b.rng.chance(0.5) ? 1.5 : 4.5) : 1.75;
    a.s0 = sc.ego.arcLength(tm) + a.speed * tm;
    a.wobble = 1.0;
    if (a.s0 < len + 50.0) sc.agents.push_back(a);
  }
  // Cross traffic on side streets, cyclists at the road edge, pedestrians on the sidewalks.
  for (int r = 1; r < static_cast<int>(sc.roads.roads().size()); ++r) {
    const double l = sc.roads.road(r).path.length();
    for (int k = 0; k < static_cast<int>(std::ceil(mult * b.rng.uniform(0.0, 1.6))); ++k) {
      Agent a = make(AgentKind::car, kMovingCar);
      a.road = r;
      a.direction = b.rng.chance(0.5) ? 1 : -1;
      a.lateral = -a.direction * 1.75;
      a.speed = b.rng.uniform(5.0, 10.0);
      a.s0 = a.direction > 0 ? b.rng.uniform(-2.0 * l, 0.5 * l) : b.rng.uniform(0.5 * l, 3.0 * l);
      sc.agents.push_back(a);
    }
  }
  const double ego_len = std::min(len, sc.ego.arcLength(duration) + 100.0);
  for (double s = 20.0; s < ego_len; s += b.rng.uniform(25.0, 60.0) / mult) {
    Agent p = make(AgentKind::person, kMovingPerson);
    const double side = b.rng.chance(0.5) ? 1.0 : -1.0;
    p.lateral = side * (main.curbOffset() + 0.5 * main.sidewalk + b.rng.normal(0.0, 0.3));
    p.direction = b.rng.chance(0.5) ? 1 : -1;
    p.speed = b.rng.uniform(0.9, 1.6);
    p.s0 = s;
    sc.agents.push_back(p);
  }
  for (double s = 60.0; s < ego_len; s += b.rng.uniform(250.0, 600.0) / mult) {
    Agent c = make(AgentKind::cyclist, kMovingBicyclist);
    c.direction = b.rng.chance(0.6) ? 1 : -1;
    // Same-direction cyclists keep to the inner lane's right edge, out of the ego's lane.
    // (on a one-lane street at the right edge: the ego's right side stays 5 cm clear).
    c.lateral = c.direction > 0 ? (main.lanes_per_direction >= 2 ? sc.ego_lateral + 2.9 : -(main.half_width - 0.45))
                                : main.half_width - 0.8;
    c.speed = b.rng.uniform(3.5, 6.5);
    c.s0 = s;
    sc.agents.push_back(c);
  }
}

}  // namespace swicp::sim::detail
