#include "swicp/sim/primitive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swicp::sim {

void Primitive::setYaw(float yaw) {
  cos_yaw = std::cos(yaw);
  sin_yaw = std::sin(yaw);
}

float Primitive::boundingRadius() const {
  switch (shape) {
    case Shape::box:
      return std::hypot(half.x(), half.y());
    case Shape::cylinder:
      return half.x();
    case Shape::ellipsoid:
      return std::max(half.x(), half.y());
  }
  return 0.0F;
}

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Slab test in the box frame (yaw rotation only: boxes stand upright like buildings and cars).
bool intersectBox(const Primitive& p, const Eigen::Vector3f& c, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                  Interval& out) {
  const Eigen::Vector3f rel = o - c;
  const float lo[3] = {p.cos_yaw * rel.x() + p.sin_yaw * rel.y(), -p.sin_yaw * rel.x() + p.cos_yaw * rel.y(), rel.z()};
  const float ld[3] = {p.cos_yaw * d.x() + p.sin_yaw * d.y(), -p.sin_yaw * d.x() + p.cos_yaw * d.y(), d.z()};
  float t0 = -kInf;
  float t1 = kInf;
  int axis = 2;
  float sign = 1.0F;
  for (int a = 0; a < 3; ++a) {
    const float h = p.half[a];
    if (std::fabs(ld[a]) < 1e-9F) {
      if (lo[a] < -h || lo[a] > h) return false;
      continue;
    }
    const float inv = 1.0F / ld[a];
    float ta = (-h - lo[a]) * inv;
    float tb = (h - lo[a]) * inv;
    float s = -1.0F;  // entering through the -h face
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1.0F;
    }
    if (ta > t0) {
      t0 = ta;
      axis = a;
      sign = s;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (t1 < 0.0F) return false;
  Eigen::Vector3f n_local = Eigen::Vector3f::Zero();
  n_local[axis] = sign;
  out.t_in = t0;
  out.t_out = t1;
  out.normal = {p.cos_yaw * n_local.x() - p.sin_yaw * n_local.y(), p.sin_yaw * n_local.x() + p.cos_yaw * n_local.y(),
                n_local.z()};
  return true;
}

bool intersectCylinder(const Primitive& p, const Eigen::Vector3f& c, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                       Interval& out) {
  const float r = p.half.x();
  const float ox = o.x() - c.x();
  const float oy = o.y() - c.y();
  const float a = d.x() * d.x() + d.y() * d.y();
  float t0 = -kInf;
  float t1 = kInf;
  bool side = true;
  if (a > 1e-12F) {
    const float b = ox * d.x() + oy * d.y();
    const float cc = ox * ox + oy * oy - r * r;
    const float disc = b * b - a * cc;
    if (disc < 0.0F) return false;
    const float sq = std::sqrt(disc);
    t0 = (-b - sq) / a;
    t1 = (-b + sq) / a;
  } else if (ox * ox + oy * oy > r * r) {
    return false;
  }
  const float oz = o.z() - c.z();
  const float h = p.half.z();
  if (std::fabs(d.z()) > 1e-9F) {
    float ta = (-h - oz) / d.z();
    float tb = (h - oz) / d.z();
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) {
      t0 = ta;
      side = false;
    }
    t1 = std::min(t1, tb);
  } else if (oz < -h || oz > h) {
    return false;
  }
  if (t0 > t1 || t1 < 0.0F) return false;
  out.t_in = t0;
  out.t_out = t1;
  if (side) {
    const Eigen::Vector3f n(ox + t0 * d.x(), oy + t0 * d.y(), 0.0F);
    out.normal = n / std::max(n.norm(), 1e-6F);
  } else {
    out.normal = {0.0F, 0.0F, d.z() < 0.0F ? 1.0F : -1.0F};
  }
  return true;
}

bool intersectEllipsoid(const Primitive& p, const Eigen::Vector3f& c, const Eigen::Vector3f& o,
                        const Eigen::Vector3f& d, Interval& out) {
  const Eigen::Vector3f inv = p.half.cwiseInverse();
  const Eigen::Vector3f lo = (o - c).cwiseProduct(inv);
  const Eigen::Vector3f ld = d.cwiseProduct(inv);
  const float a = ld.squaredNorm();
  const float b = lo.dot(ld);
  const float cc = lo.squaredNorm() - 1.0F;
  const float disc = b * b - a * cc;
  if (disc < 0.0F) return false;
  const float sq = std::sqrt(disc);
  out.t_in = (-b - sq) / a;
  out.t_out = (-b + sq) / a;
  if (out.t_out < 0.0F) return false;
  const Eigen::Vector3f n = (lo + out.t_in * ld).cwiseProduct(inv);
  out.normal = n / std::max(n.norm(), 1e-6F);
  return true;
}

}  // namespace

bool intersect(const Primitive& p, const Eigen::Vector3f& center, const Eigen::Vector3f& origin,
               const Eigen::Vector3f& dir, Interval& out) {
  switch (p.shape) {
    case Shape::box:
      return intersectBox(p, center, origin, dir, out);
    case Shape::cylinder:
      return intersectCylinder(p, center, origin, dir, out);
    case Shape::ellipsoid:
      return intersectEllipsoid(p, center, origin, dir, out);
  }
  return false;
}

}  // namespace swicp::sim
