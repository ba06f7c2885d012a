#pragma once
// Helpers the scenario builders share to put static objects into the world (private to the module).
#include <cmath>

#include "swicp/sim/scene.hpp"

namespace swicp::sim::detail {

inline double groundZ(const Builder& b, double x, double y) { return b.scene.ground->surfaceHeight(x, y); }

inline Primitive& addBox(Builder& b, std::uint16_t label, const Eigen::Vector2d& xy, double yaw, double z_bottom,
                         double hx, double hy, double hz, double refl, std::uint16_t instance = 0) {
  Primitive p;
  p.shape = Shape::box;
  p.label = label;
  p.instance = instance;
  p.reflectivity = static_cast<float>(refl);
  p.center = Eigen::Vector3f(static_cast<float>(xy.x()), static_cast<float>(xy.y()), static_cast<float>(z_bottom + hz));
  p.half = Eigen::Vector3f(static_cast<float>(hx), static_cast<float>(hy), static_cast<float>(hz));
  p.setYaw(static_cast<float>(yaw));
  b.statics.push_back(p);
  return b.statics.back();
}

inline Primitive& addCylinder(Builder& b, std::uint16_t label, const Eigen::Vector2d& xy, double z_bottom,
                              double radius, double height, double refl) {
  Primitive p;
  p.shape = Shape::cylinder;
  p.label = label;
  p.reflectivity = static_cast<float>(refl);
  p.center = Eigen::Vector3f(static_cast<float>(xy.x()), static_cast<float>(xy.y()),
                             static_cast<float>(z_bottom + 0.5 * height));
  p.half = Eigen::Vector3f(static_cast<float>(radius), static_cast<float>(radius), static_cast<float>(0.5 * height));
  b.statics.push_back(p);
  return b.statics.back();
}

/// A foliage ellipsoid: rays penetrate an exponential depth with mean `mfp`; the centre sways.
inline Primitive& addFoliage(Builder& b, std::uint16_t label, const Eigen::Vector3d& c, const Eigen::Vector3d& radii,
                             double mfp, double sway) {
  Primitive p;
  p.shape = Shape::ellipsoid;
  p.material = Material::foliage;
  p.label = label;
  p.reflectivity = static_cast<float>(b.rng.uniform(0.3, 0.55));
  p.center = c.cast<float>();
  p.half = radii.cast<float>();
  p.density = static_cast<float>(mfp);
  p.sway = static_cast<float>(sway);
  p.phase = static_cast<float>(b.rng.uniform(0.0, 6.28));
  b.statics.push_back(p);
  return b.statics.back();
}

/// Trunk plus crown (urban: trunk 71 / vegetation 70; off-road: both "tree").
inline void addTree(Builder& b, std::uint16_t trunk_label, std::uint16_t crown_label, const Eigen::Vector2d& xy,
                    double scale) {
  const double z = groundZ(b, xy.x(), xy.y());
  const double trunk_h = scale * b.rng.uniform(1.2, 2.8);
  const double r = scale * b.rng.uniform(0.1, 0.25);
  addCylinder(b, trunk_label, xy, z - 0.2, r, trunk_h + 0.2 + 0.8 * scale, 0.3);
  const double rx = scale * b.rng.uniform(1.6, 3.4);
  const double rz = scale * b.rng.uniform(1.5, 3.2);
  const Eigen::Vector3d c(xy.x() + b.rng.normal(0.0, 0.2), xy.y() + b.rng.normal(0.0, 0.2), z + trunk_h + 0.6 * rz);
  addFoliage(b, crown_label, c, Eigen::Vector3d(rx, rx * b.rng.uniform(0.8, 1.2), rz), b.rng.uniform(0.4, 1.1),
             b.rng.uniform(0.03, 0.12) * scale);
}

/// A run of boxes following a road at `lateral` from s0 to s1 (fences, hedges, guard rails, walls).
inline void addRun(Builder& b, int road, double s0, double s1, double lateral, double z_offset, double height,
                   double thickness, std::uint16_t label, Material material, double density, double refl,
                   double piece = 3.0) {
  const Path2D& path = b.scene.roads.road(road).path;
  for (double s = s0; s < s1 - 0.2; s += piece) {
    const double e = std::min(s + piece, s1);
    const Eigen::Vector2d a = path.offsetPoint(s, lateral);
    const Eigen::Vector2d c = path.offsetPoint(e, lateral);
    const Eigen::Vector2d mid = 0.5 * (a + c);
    const Eigen::Vector2d d = c - a;
    if (d.norm() < 0.1) continue;
    if (b.scene.roads.clearance(mid.x(), mid.y()) < 0.1) continue;  // never across a side street
    const double z = std::min(groundZ(b, a.x(), a.y()), groundZ(b, c.x(), c.y()));
    Primitive& p = addBox(b, label, mid, std::atan2(d.y(), d.x()), z + z_offset - 0.1, 0.5 * d.norm() + 0.02,
                          0.5 * thickness, 0.5 * height + 0.05, refl);
    p.material = material;
    p.density = static_cast<float>(density);
  }
}

/// True when a yaw-oriented footprint (centre, half sizes) keeps `margin` metres from every road edge.
inline bool footprintClear(const Builder& b, const Eigen::Vector2d& c, double yaw, double hx, double hy,
                           double margin) {
  const Eigen::Vector2d f(std::cos(yaw), std::sin(yaw));
  const Eigen::Vector2d l(-f.y(), f.x());
  const Eigen::Vector2d pts[5] = {c, c + hx * f + hy * l, c + hx * f - hy * l, c - hx * f + hy * l,
                                  c - hx * f - hy * l};
  for (const auto& p : pts)
    if (b.scene.roads.clearance(p.x(), p.y()) < margin) return false;
  return true;
}

}  // namespace swicp::sim::detail
