#include "swicp/sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "swicp/core/error.hpp"
#include "swicp/core/label_map.hpp"
#include "swicp/core/spelling.hpp"

namespace swicp::sim {

std::vector<std::string> scenarioNames() { return {"urban", "urban-dynamic", "highway", "offroad"}; }

std::string defaultSensor(const std::string& scenario) { return scenario == "offroad" ? "os1-64" : "hdl64"; }

namespace detail {

Path2D pathFromSegments(const std::vector<std::pair<double, double>>& segments, double ramp) {
  // Curvature changes linearly over `ramp` metres between segments (clothoid-like transitions), so the
  // ego's yaw rate never jumps.
  std::vector<double> kappa;
  double current = 0.0;
  for (const auto& [length, k] : segments) {
    const int n = std::max(1, static_cast<int>(length / Path2D::kSpacing));
    const int nr = std::min(n, static_cast<int>(ramp / Path2D::kSpacing));
    for (int i = 0; i < n; ++i) {
      const double f = nr > 0 && i < nr ? static_cast<double>(i + 1) / nr : 1.0;
      kappa.push_back(current + f * (k - current));
    }
    current = k;
  }
  return Path2D::fromCurvature(Eigen::Vector2d::Zero(), 0.0, kappa);
}

double timeAtArc(const EgoMotion& ego, double s) {
  const double step = 0.05;
  for (double t = 0.0; t <= ego.duration(); t += step)
    if (ego.arcLength(t) >= s) return t;
  return ego.duration();
}

}  // namespace detail

namespace {

GroundStyle styleOf(const std::string& scenario) {
  if (scenario == "highway") return GroundStyle::highway;
  if (scenario == "offroad") return GroundStyle::offroad;
  return GroundStyle::urban;
}

SpeedPlan speedPlan(const std::string& scenario) {
  SpeedPlan p;  // urban: KITTI 00 averages 8.2 m/s including its stops
  p.v_min = 7.0;
  p.v_max = 12.0;
  p.lateral_accel = 2.5;
  p.stop_max = 5.0;
  if (scenario == "highway") {
    p.v_min = 20.0;
    p.v_max = 30.0;
    p.change_min = 300.0;
    p.change_max = 900.0;
    p.lateral_accel = 1.5;
    p.accel = 0.8;
    p.decel = 1.5;
  } else if (scenario == "offroad") {
    p.v_min = 2.0;
    p.v_max = 6.0;
    p.change_min = 20.0;
    p.change_max = 60.0;
    p.lateral_accel = 1.2;
    p.accel = 0.6;
    p.decel = 1.0;
    p.stop_min = 1.0;
    p.stop_max = 4.0;
  }
  return p;
}

// A recorded trajectory becomes the ego road: the carriageway centre runs 1.75 m left of the sensor
// (one lane per direction, the ego in the right-hand lane) at the recorded height minus the mount.
void recordedRoad(const PoseList& poses, double mount, Scene& scene) {
  const bool highway = scene.scenario == "highway";
  Points2d xy;
  std::vector<double> z;
  for (const auto& pose : poses) {
    const Eigen::Vector2d p = pose.translation().head<2>();
    if (!xy.empty() && (p - xy.back()).norm() < 0.05) continue;
    xy.push_back(p);
    z.push_back(pose.translation().z() - mount);
  }
  if (xy.size() < 2) {  // a standing ego: give it a short road along its heading
    const Eigen::Vector2d p = poses.front().translation().head<2>();
    const Eigen::Vector2d f = poses.front().linear().col(0).head<2>().normalized();
    xy = {p - 30.0 * f, p + 30.0 * f};
    z = {poses.front().translation().z() - mount, poses.front().translation().z() - mount};
  }
  // Extend both ends so the world continues beyond the first and last pose.
  const Eigen::Vector2d head = (xy[1] - xy[0]).normalized();
  const Eigen::Vector2d tail = (xy[xy.size() - 1] - xy[xy.size() - 2]).normalized();
  xy.insert(xy.begin(), xy.front() - 60.0 * head);
  z.insert(z.begin(), z.front());
  xy.push_back(xy.back() + 60.0 * tail);
  z.push_back(z.back());
  const Path2D centre = Path2D::fromPolyline(xy, z);
  Points2d shifted;
  std::vector<double> shifted_z;
  for (double s = 0.0; s <= centre.length(); s += Path2D::kSpacing) {
    shifted.push_back(centre.offsetPoint(s, highway ? 6.625 : 1.75));
    shifted_z.push_back(centre.at(s).z);
  }
  Road road;
  road.path = Path2D::fromPolyline(shifted, shifted_z);
  road.half_width = highway ? 12.25 : 3.5;
  road.parking = highway ? 0.0 : 2.0;
  road.sidewalk = highway ? 0.0 : 2.5;
  road.lanes_per_direction = highway ? 3 : 1;
  scene.roads.add(std::move(road));
  scene.ego_lateral = highway ? -6.625 : -1.75;
}

// The recorded poses of the simulated frames and the one after (the last sweep's end), or the last
// pose again where the file ends there.
PoseList simulatedPoses(const PoseList& recorded, std::size_t frames) {
  PoseList poses(recorded.begin(), recorded.begin() + static_cast<std::ptrdiff_t>(frames));
  poses.push_back(recorded.size() > frames ? recorded[frames] : poses.back());
  return poses;
}

std::vector<std::pair<int, int>> visibleChunks(const Scene& scene, double radius) {
  std::vector<std::pair<int, int>> chunks;
  const int reach = static_cast<int>(std::ceil(radius / Terrain::kChunkSize));
  for (std::size_t k = 0; k < scene.frames; ++k) {
    const Eigen::Vector3d p = scene.ego.pose(scene.frameTime(k)).translation();
    const auto [cx, cy] = Terrain::chunkOf(p.x(), p.y());
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const double ex = std::max(0.0, (std::abs(dx) - 1.0) * Terrain::kChunkSize);
        const double ey = std::max(0.0, (std::abs(dy) - 1.0) * Terrain::kChunkSize);
        if (ex * ex + ey * ey <= radius * radius) chunks.emplace_back(cx + dx, cy + dy);
      }
    }
  }
  return chunks;
}

void addRoads(detail::Builder& b) {
  const std::string& s = b.scene.scenario;
  if (s == "highway")
    detail::highwayRoads(b);
  else if (s == "offroad")
    detail::offroadRoads(b);
  else
    detail::urbanRoads(b);
}

void addObjectsAndAgents(detail::Builder& b) {
  const std::string& s = b.scene.scenario;
  if (s == "highway") {
    detail::highwayObjects(b);
    detail::highwayAgents(b);
  } else if (s == "offroad") {
    detail::offroadObjects(b);
    detail::offroadAgents(b);
  } else {
    detail::urbanObjects(b);
    detail::urbanAgents(b);
  }
}

}  // namespace

std::unique_ptr<Scene> buildScene(const SceneRequest& request) {
  const auto names = scenarioNames();
  if (std::find(names.begin(), names.end(), request.scenario) == names.end()) {
    const std::string hint = closestMatch(request.scenario, names);
    throw Error("--scenario: unknown scenario '" + request.scenario +
                "' (known: urban, urban-dynamic, highway, offroad" +
                (hint.empty() ? std::string(")") : "; did you mean '" + hint + "'?)"));
  }
  if (request.frames == 0) throw Error("--frames: must be at least 1");
  if (!(request.rate > 0.0 && request.rate <= 100.0))
    throw Error("--rate: must be in (0, 100] Hz (got " + std::to_string(request.rate) + ")");
  if (request.recorded && request.platform != Platform::car)
    throw Error("--platform: --trajectory replays a recorded drive; only --platform car can follow it");
  if (request.recorded && request.rate != 10.0)
    throw Error("--rate: --trajectory replays poses recorded at 10 Hz; use --rate 10");
  if (request.recorded && request.recorded->size() < request.frames)
    throw Error("--trajectory: fewer poses than --frames");
  // A replayed drive's world and ego both come from the simulated frames only, not the whole file:
  // where a drive returns to a place its recorded heights disagree (KITTI's ground truth by up to 6.5 m
  // on sequence 08), one static ground cannot match both passes, and a drive's first 800 m would run
  // over ground laid at the height of its later passes (up to 8 m below the sensor on 08 and 09).
  const PoseList recorded = request.recorded ? simulatedPoses(*request.recorded, request.frames) : PoseList{};
  auto scene = std::make_unique<Scene>();
  Scene& sc = *scene;
  sc.scenario = request.scenario;
  sc.ontology = request.scenario == "offroad" ? "rellis3d" : "semantickitti";
  sc.outlier_label = request.scenario == "offroad" ? 0 : 1;
  sc.seed = request.seed;
  sc.frames = request.frames;
  sc.platform = request.platform;
  sc.frame_period = 1.0 / request.rate;
  sc.sensor = request.sensor;
  sc.grass_mfp = request.scenario == "offroad" ? 0.3 : 0.12;

  detail::Builder b{sc,
                    Rng(hashCombine(request.seed, 0xB0B)),
                    {},
                    1,
                    0.0,
                    request.scenario == "urban-dynamic",
                    request.recorded.has_value(),
                    {}};
  const double duration = sc.duration() + 1.0;
  const SpeedPlan plan = speedPlan(request.scenario);
  // Planned for the fastest the carrier goes, so the route never runs out (walkers: 1.6 m/s).
  b.route_length = duration * (request.platform == Platform::car ? plan.v_max : 1.6) + 250.0;
  if (request.recorded) {
    recordedRoad(recorded, sc.sensor.mount_height, sc);
    b.route_length = sc.roads.road(0).path.length();
    if (request.scenario == "urban" || request.scenario == "urban-dynamic") detail::urbanRoads(b);  // side streets
  } else {
    addRoads(b);
  }
  sc.ground =
      std::make_unique<LayoutGround>(sc.roads, styleOf(request.scenario), request.seed, request.recorded.has_value());
  if (request.recorded) {
    sc.ego = EgoMotion::recorded(recorded, sc.frame_period);
  } else if (request.platform != Platform::car) {
    detail::carriedEgo(b, duration);
  } else {
    SpeedPlan p = plan;
    p.stops = b.stops;
    Rng speed_rng(hashCombine(request.seed, 0x5EED));
    const auto count = static_cast<std::size_t>(duration / EgoMotion::kTableDt) + 2;
    const auto arc = planArcLength(sc.roads.road(0).path, p, 30.0, EgoMotion::kTableDt, count, speed_rng);
    const LayoutGround& ground = *sc.ground;
    sc.ego = EgoMotion::driven(
        sc.roads.road(0).path, sc.ego_lateral, arc,
        [&ground](double x, double y) { return ground.surfaceHeight(x, y); }, sc.sensor.mount_height);
  }
  addObjectsAndAgents(b);
  if (request.platform != Platform::car) detail::clearWalkway(b);
  Terrain terrain;
  terrain.build(*sc.ground, visibleChunks(sc, std::min<double>(sc.sensor.max_range, 110.0) + 6.0));
  sc.world = World(std::move(terrain), std::move(b.statics), static_cast<float>(sc.grass_mfp));
  return scene;
}

}  // namespace swicp::sim
