#pragma once
// A small deterministic scene for pipeline tests: axis-aligned rectangular patches (ground, walls,
// boxes, poles) sampled afresh every frame, so no two scans share exact points, as with a real sensor.
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <pcl/point_cloud.h>

#include "swicp/core/point_types.hpp"

namespace swicp::test {

struct Patch {
  Eigen::Vector3d corner;
  Eigen::Vector3d edge_a;
  Eigen::Vector3d edge_b;
  std::uint32_t label;
};

class SyntheticScene {
 public:
  void add(const Eigen::Vector3d& corner, const Eigen::Vector3d& a, const Eigen::Vector3d& b, std::uint32_t label) {
    patches_.push_back({corner, a, b, label});
  }
  /// A box standing on the ground (four walls and the roof).
  void addBox(double x0, double y0, double sx, double sy, double h, std::uint32_t label) {
    const Eigen::Vector3d c(x0, y0, 0.0);
    add(c, {sx, 0, 0}, {0, 0, h}, label);
    add(c, {0, sy, 0}, {0, 0, h}, label);
    add(c + Eigen::Vector3d(sx, 0, 0), {0, sy, 0}, {0, 0, h}, label);
    add(c + Eigen::Vector3d(0, sy, 0), {sx, 0, 0}, {0, 0, h}, label);
    add(c + Eigen::Vector3d(0, 0, h), {sx, 0, 0}, {0, sy, 0}, label);
  }

  /// Points (sensor frame) of the patches within `range` of the sensor at `pose`, `density` per m².
  [[nodiscard]] pcl::PointCloud<ScanPoint> scan(const Eigen::Isometry3d& pose, std::uint32_t seed, double range = 40.0,
                                                double density = 6.0) const {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    pcl::PointCloud<ScanPoint> cloud;
    const Eigen::Isometry3d inverse = pose.inverse();
    for (const auto& patch : patches_) {
      const double area = patch.edge_a.cross(patch.edge_b).norm();
      const auto count = static_cast<int>(area * density);
      for (int i = 0; i < count; ++i) {
        const Eigen::Vector3d world = patch.corner + unit(rng) * patch.edge_a + unit(rng) * patch.edge_b;
        if ((world - pose.translation()).norm() > range) continue;
        const Eigen::Vector3d p = inverse * world;
        cloud.push_back(ScanPoint(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), 0.0F,
                                  patch.label, 0.9F));
      }
    }
    cloud.width = static_cast<std::uint32_t>(cloud.size());
    cloud.height = 1;
    return cloud;
  }

 private:
  std::vector<Patch> patches_;
};

/// A 200 m street along +x: ground, building fronts with recesses at y = ±9 m, boxes and poles.
inline SyntheticScene street() {
  SyntheticScene s;
  s.add({-50, -12, 0}, {250, 0, 0}, {0, 24, 0}, 40);  // road
  for (int k = 0; k < 25; ++k) {
    const double x = -50.0 + 10.0 * k;
    const double left = 9.0 + ((k % 3 == 0) ? 3.0 : 0.0);  // recesses: faces with normals along x
    const double right = -9.0 - ((k % 4 == 1) ? 3.0 : 0.0);
    s.add({x, left, 0}, {10, 0, 0}, {0, 0, 8.0 + (k % 4)}, 50);
    s.add({x, 9.0, 0}, {0, 3, 0}, {0, 0, 8.0}, 50);
    s.add({x, right, 0}, {10, 0, 0}, {0, 0, 6.0 + (k % 5)}, 50);
    s.add({x, -9.0, 0}, {0, -3, 0}, {0, 0, 6.0}, 50);
    s.addBox(x + 2.0, 5.0 - (k % 2), 0.4, 0.4, 4.0, 80);              // poles
    s.addBox(x + 6.0, (k % 2 == 0) ? 4.0 : -6.0, 2.5, 2.5, 2.5, 52);  // kiosks
    if (k % 2 == 1) s.addBox(x + 1.0, -6.5, 4.0, 1.8, 1.5, 10);       // parked cars
  }
  return s;
}

/// Only the road: a featureless plane (x, y and yaw unobservable).
inline SyntheticScene plane() {
  SyntheticScene s;
  s.add({-100, -100, 0}, {300, 0, 0}, {0, 200, 0}, 40);
  return s;
}

/// A corridor along x: ground and two flat walls, no feature along the axis.
inline SyntheticScene corridor() {
  SyntheticScene s;
  s.add({-100, -4, 0}, {300, 0, 0}, {0, 8, 0}, 40);
  s.add({-100, -4, 0}, {300, 0, 0}, {0, 0, 4}, 50);
  s.add({-100, 4, 0}, {300, 0, 0}, {0, 0, 4}, 50);
  s.add({-100, -4, 4}, {300, 0, 0}, {0, 8, 0}, 50);
  return s;
}

/// A highway along x: a wide road, guard rails on both sides and a sign every 30 m, the only
/// features that pin the forward direction.
inline SyntheticScene highway() {
  SyntheticScene s;
  s.add({-100, -15, 0}, {500, 0, 0}, {0, 30, 0}, 40);
  s.add({-100, -8, 0}, {500, 0, 0}, {0, 0, 0.8}, 51);
  s.add({-100, 8, 0}, {500, 0, 0}, {0, 0, 0.8}, 51);
  for (int k = 0; k < 16; ++k) {
    const double x = -95.0 + 30.0 * k;
    const double y = (k % 2 == 0) ? 8.5 : -10.5;
    s.addBox(x, y, 0.4, 0.4, 3.0, 80);
    s.add({x, y - 0.8, 3.0}, {0, 2.0, 0}, {0, 0, 1.5}, 81);  // a sign board facing the traffic
  }
  return s;
}

/// Sensor 1.8 m above the road, moving along x with a gentle yaw rate.
inline Eigen::Isometry3d drivePose(std::size_t frame, double step = 1.0, double yaw_rate = 0.005) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  const double yaw = yaw_rate * static_cast<double>(frame);
  p.translation() = Eigen::Vector3d(step * static_cast<double>(frame), 0.3 * std::sin(0.1 * frame), 1.8);
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

}  // namespace swicp::test
