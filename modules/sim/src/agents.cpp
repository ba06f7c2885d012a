#include "swicp/sim/agents.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "swicp/sim/terrain.hpp"

namespace swicp::sim {

namespace {
AgentPart box(float x, float y, float z, float hx, float hy, float hz, float refl) {
  return {Shape::box, {x, y, z}, {hx, hy, hz}, refl};
}
AgentPart blob(float x, float y, float z, float rx, float ry, float rz, float refl) {
  return {Shape::ellipsoid, {x, y, z}, {rx, ry, rz}, refl};
}
float paint(Rng& rng) { return static_cast<float>(rng.uniform(0.04, 0.5)); }
}  // namespace

std::vector<AgentPart> agentShape(AgentKind kind, Rng& rng) {
  const auto u = [&](double a, double b) { return static_cast<float>(rng.uniform(a, b)); };
  switch (kind) {
    case AgentKind::car: {
      const float hl = u(1.9, 2.45), hw = u(0.85, 0.98), refl = paint(rng);
      return {box(0, 0, 0.62F, hl, hw, 0.36F, refl),
              box(-0.25F * hl / 2, 0, 1.2F, 0.55F * hl, hw - 0.08F, u(0.22, 0.32), 0.12F),
              box(hl - 0.05F, 0, 0.55F, 0.06F, hw * 0.8F, 0.12F, 0.9F)};  // plate/lights: retro-reflective
    }
    case AgentKind::truck: {
      const float hl = u(3.5, 6.0), refl = paint(rng);
      return {box(hl + 0.8F, 0, 1.55F, 0.9F, 1.2F, 1.2F, refl), box(-0.2F, 0, 2.0F, hl, 1.25F, 1.55F, 0.35F),
              box(hl + 0.8F, 0, 0.55F, 0.9F, 1.1F, 0.3F, 0.2F)};
    }
    case AgentKind::bus:
      return {box(0, 0, 1.75F, u(5.5, 6.2), 1.27F, 1.45F, paint(rng))};
    case AgentKind::van:
      return {box(0, 0, 1.2F, u(2.4, 3.0), 1.0F, u(0.85, 1.1), paint(rng))};
    case AgentKind::cyclist:
      return {box(0, 0, 0.5F, 0.85F, 0.05F, 0.4F, 0.3F), box(-0.1F, 0, 1.25F, 0.22F, 0.2F, 0.35F, 0.25F),
              blob(0.05F, 0, 1.72F, 0.13F, 0.12F, 0.14F, 0.2F)};
    case AgentKind::motorcyclist:
      return {box(0, 0, 0.6F, 1.05F, 0.35F, 0.4F, paint(rng)), box(-0.15F, 0, 1.3F, 0.25F, 0.25F, 0.35F, 0.2F),
              blob(0, 0, 1.75F, 0.15F, 0.14F, 0.15F, 0.3F)};
    case AgentKind::person: {
      const float h = u(0.9, 1.05);
      return {box(0, 0, 0.45F * h, 0.14F, 0.18F, 0.45F * h, 0.25F),
              box(0, 0, 1.2F * h, 0.13F, 0.24F, 0.32F * h, u(0.1, 0.5)),
              blob(0, 0, 1.65F * h, 0.11F, 0.1F, 0.12F, 0.2F)};
    }
    case AgentKind::offroad_vehicle:
      return {box(0, 0, 0.8F, 1.6F, 0.9F, 0.45F, paint(rng)), box(-0.3F, 0, 1.5F, 0.9F, 0.8F, 0.3F, 0.15F)};
  }
  return {};
}

float agentHalfLength(const std::vector<AgentPart>& parts) {
  float m = 0.0F;
  for (const auto& p : parts) m = std::max(m, std::fabs(p.offset.x()) + p.half.x());
  return m;
}

void placeParts(const std::vector<AgentPart>& parts, std::uint16_t label, std::uint16_t instance, double x, double y,
                double z, double yaw, std::vector<Primitive>& out) {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  for (const auto& part : parts) {
    Primitive p;
    p.shape = part.shape;
    p.label = label;
    p.instance = instance;
    p.reflectivity = part.reflectivity;
    p.half = part.half;
    p.center = Eigen::Vector3f(static_cast<float>(x + c * part.offset.x() - s * part.offset.y()),
                               static_cast<float>(y + s * part.offset.x() + c * part.offset.y()),
                               static_cast<float>(z + part.offset.z()));
    p.setYaw(static_cast<float>(yaw));
    out.push_back(p);
  }
}

bool agentPlacement(const Agent& a, const RoadNetwork& roads, double t, double ego_s, Eigen::Vector2d& xy,
                    double& yaw) {
  if (t < a.t_begin || t > a.t_end) return false;
  const Road& road = roads.road(a.road);
  const double breathe = a.wobble * std::sin(2.0 * std::numbers::pi * t / a.wobble_period + a.phase);
  const double s =
      a.motion == AgentMotion::follow_ego ? ego_s + a.s0 + breathe : a.s0 + a.direction * a.speed * t + breathe;
  if (s < 3.0 || s > road.path.length() - 3.0) return false;
  const PathSample ps = road.path.at(s);
  xy = road.path.offsetPoint(s, a.lateral);
  yaw = ps.heading + (a.direction < 0 ? std::numbers::pi : 0.0);
  return true;
}

std::vector<Primitive> agentPrimitives(const std::vector<Agent>& agents, const RoadNetwork& roads,
                                       const Terrain& terrain, double t, double ego_s, const Eigen::Vector3d& sensor,
                                       double reach) {
  std::vector<Primitive> out;
  for (const auto& a : agents) {
    Eigen::Vector2d xy;
    double yaw = 0.0;
    if (!agentPlacement(a, roads, t, ego_s, xy, yaw)) continue;
    if ((xy - sensor.head<2>()).squaredNorm() > reach * reach) continue;
    float z = 0.0F;
    if (!terrain.heightAt(static_cast<float>(xy.x()), static_cast<float>(xy.y()), z)) continue;
    placeParts(a.parts, a.label, a.instance, xy.x(), xy.y(), z, yaw, out);
  }
  return out;
}

}  // namespace swicp::sim
