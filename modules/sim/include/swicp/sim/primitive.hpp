#pragma once
// World primitives the ray caster intersects analytically: yaw-oriented boxes, vertical cylinders and
// axis-aligned ellipsoids. A material decides what a ray does on entry: solids stop it, foliage lets
// it penetrate an exponentially distributed depth (so crowns and bushes return different points every
// scan), porous surfaces (chain-link fences, guard-rail gaps) let it pass through world-fixed holes.
#include <cstdint>

#include <Eigen/Core>

namespace swicp::sim {

enum class Shape : std::uint8_t { box, cylinder, ellipsoid };
enum class Material : std::uint8_t { solid, foliage, porous };

struct Primitive {
  Shape shape = Shape::box;
  Material material = Material::solid;
  std::uint16_t label = 0;     // raw dataset class id
  std::uint16_t instance = 0;  // SemanticKITTI instance id (things only), 0 otherwise
  float reflectivity = 0.3F;   // Lambertian albedo in [0,1] at the sensor wavelength
  Eigen::Vector3f center = Eigen::Vector3f::Zero();
  /// box: half extents in the local frame; cylinder: (radius, radius, half height); ellipsoid: radii.
  Eigen::Vector3f half = Eigen::Vector3f::Ones();
  float cos_yaw = 1.0F;
  float sin_yaw = 0.0F;
  /// foliage: mean free path of a ray inside the volume (m); porous: probability a ray passes.
  float density = 0.0F;
  /// foliage: wind-sway amplitude (m) of the centre; phase de-synchronises neighbours.
  float sway = 0.0F;
  float phase = 0.0F;

  void setYaw(float yaw);
  /// Radius of the vertical bounding cylinder around `center` (for grid bucketing).
  [[nodiscard]] float boundingRadius() const;
};

/// Where a ray enters and leaves a primitive (t_in may be < 0 when the origin is inside).
struct Interval {
  float t_in = 0.0F;
  float t_out = 0.0F;
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // outward normal at entry (world frame)
};

/// Analytic ray/volume test; `center` overrides the primitive's centre (wind sway, moving agents).
bool intersect(const Primitive& p, const Eigen::Vector3f& center, const Eigen::Vector3f& origin,
               const Eigen::Vector3f& dir, Interval& out);

}  // namespace swicp::sim
