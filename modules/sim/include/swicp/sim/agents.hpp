#pragma once
// Moving agents (cars, trucks, buses, cyclists, pedestrians, off-road vehicles and people): rigid sets of
// parts that follow a road at their own speed, or keep station with the ego car (the hard case for
// odometry: a large object that moves with the sensor for many seconds).
#include <cstdint>
#include <vector>

#include "swicp/sim/primitive.hpp"
#include "swicp/sim/roads.hpp"
#include "swicp/sim/random.hpp"

namespace swicp::sim {

class Terrain;

struct AgentPart {
  Shape shape = Shape::box;
  Eigen::Vector3f offset = Eigen::Vector3f::Zero();  // agent frame: x forward, y left, z up from the ground
  Eigen::Vector3f half = Eigen::Vector3f::Ones();
  float reflectivity = 0.3F;
};

enum class AgentMotion : std::uint8_t { along_road, follow_ego };

struct Agent {
  std::uint16_t label = 0;
  std::uint16_t instance = 0;
  std::vector<AgentPart> parts;
  int road = 0;
  double lateral = 0.0;  // m left of the road centre
  int direction = 1;     // +1 with the road's arc length, -1 against it (oncoming)
  AgentMotion motion = AgentMotion::along_road;
  double s0 = 0.0;      // along_road: arc length at t=0; follow_ego: gap to the ego's arc length
  double speed = 0.0;   // m/s (along_road)
  double wobble = 0.0;  // m amplitude of slow speed variation (gap breathing)
  double wobble_period = 20.0;
  double phase = 0.0;
  double t_begin = -1e9;
  double t_end = 1e9;
};

/// Shapes with randomised dimensions; `kind` is one of car, truck, bus, van, cyclist, motorcyclist,
/// person, offroad_vehicle.
enum class AgentKind : std::uint8_t { car, truck, bus, van, cyclist, motorcyclist, person, offroad_vehicle };
std::vector<AgentPart> agentShape(AgentKind kind, Rng& rng);
/// Half length of the shape (for spacing agents along a road).
float agentHalfLength(const std::vector<AgentPart>& parts);

/// Where agent `a` stands at time t (road position and heading); false when it is not active or off
/// its road. `ego_s` is the ego's arc length on road 0.
bool agentPlacement(const Agent& a, const RoadNetwork& roads, double t, double ego_s, Eigen::Vector2d& xy, double& yaw);

/// World-frame primitives of all active agents at time t. `ego_s` is the ego's arc length on road 0.
/// Agents farther than `reach` from `sensor` (xy) are left out.
std::vector<Primitive> agentPrimitives(const std::vector<Agent>& agents, const RoadNetwork& roads,
                                       const Terrain& terrain, double t, double ego_s, const Eigen::Vector3d& sensor,
                                       double reach);

/// Same placement for static objects: primitives of `parts` standing at (x, y, z) with heading yaw.
void placeParts(const std::vector<AgentPart>& parts, std::uint16_t label, std::uint16_t instance, double x, double y,
                double z, double yaw, std::vector<Primitive>& out);

}  // namespace swicp::sim
