#pragma once
// A complete simulated scene: roads, ground, static objects, moving agents, ego motion and the ray-cast
// world, built deterministically from (scenario, seed, frames, sensor[, recorded trajectory]).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swicp/sim/agents.hpp"
#include "swicp/sim/ego.hpp"
#include "swicp/sim/ground.hpp"
#include "swicp/sim/platform.hpp"
#include "swicp/sim/roads.hpp"
#include "swicp/sim/sensor.hpp"
#include "swicp/sim/world.hpp"

namespace swicp::sim {

struct SceneRequest {
  std::string scenario = "urban";  // urban | urban-dynamic | highway | offroad
  std::size_t frames = 100;
  std::uint64_t seed = 1;
  SensorModel sensor;
  /// Replay these sensor poses (world frame, z up, one per frame) instead of planning a drive.
  std::optional<PoseList> recorded;
  Platform platform = Platform::car;
  /// Frames per second. The sweep of each frame still lasts the sensor's rotation period: at 2 Hz the
  /// frames are every fifth sweep of a 10 Hz sensor.
  double rate = 10.0;
};

struct Scene {
  std::string scenario;
  std::string ontology;  // "semantickitti" or "rellis3d"
  std::uint64_t seed = 1;
  std::size_t frames = 0;
  Platform platform = Platform::car;
  double frame_period = 0.1;  // s between frames (1 / rate)
  SensorModel sensor;
  RoadNetwork roads;  // road 0 is the ego's
  double ego_lateral = 0.0;
  std::unique_ptr<LayoutGround> ground;
  std::vector<Agent> agents;
  EgoMotion ego;
  World world;
  std::uint16_t outlier_label = 1;  // spurious returns ("outlier" / RELLIS "void")
  double grass_mfp = 0.15;

  [[nodiscard]] double frameTime(std::size_t frame) const { return static_cast<double>(frame) * frame_period; }
  /// Time covered by the frames (the last sweep starts at frameTime(frames - 1) < duration()).
  [[nodiscard]] double duration() const { return static_cast<double>(frames) * frame_period; }
};

std::vector<std::string> scenarioNames();
/// Default sensor model per scenario: hdl64 for urban/highway, os1-64 for offroad.
std::string defaultSensor(const std::string& scenario);
/// Throws swicp::Error for an unknown scenario (message lists the known ones).
std::unique_ptr<Scene> buildScene(const SceneRequest& request);

// Scenario builders (one file each): add roads, then (after the ground exists) statics and agents.
namespace detail {
struct Builder {
  Scene& scene;
  Rng rng;
  std::vector<Primitive> statics;
  std::uint16_t next_instance = 1;
  double route_length = 0.0;
  bool dynamic_stress = false;
  bool recorded = false;
  std::vector<double> stops;  // ego-road arc lengths where the ego may stop (junctions)
  std::uint16_t instance() { return next_instance == 0xFFFF ? next_instance : next_instance++; }
};
void urbanRoads(Builder& b);
void urbanObjects(Builder& b);
void urbanAgents(Builder& b);
void highwayRoads(Builder& b);
void highwayObjects(Builder& b);
void highwayAgents(Builder& b);
void offroadRoads(Builder& b);
void offroadObjects(Builder& b);
void offroadAgents(Builder& b);
/// Integrated curvature profile -> path; segments of (length, curvature) with ramps between them.
Path2D pathFromSegments(const std::vector<std::pair<double, double>>& segments, double ramp);
/// Seconds of ego time at which the ego's arc length first reaches s (or the end).
double timeAtArc(const EgoMotion& ego, double s);
/// Carried platforms (platform_scene.cpp): the ego motion along the walk line beside road 0, the
/// sensor's mount height and the blind box of the carrier's body.
void carriedEgo(Builder& b, double duration);
/// Removes static objects and moving agents that would touch the walker or robot at some instant.
void clearWalkway(Builder& b);
}  // namespace detail

}  // namespace swicp::sim
