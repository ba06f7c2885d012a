#pragma once
// Synthetic structured scenes with exact normals, known transforms, and KITTI .bin loading for the
// registration tests and benchmarks.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>
#include <pcl/point_cloud.h>

#include "swicp/core/point_types.hpp"

namespace swicp::test {

using MapCloud = pcl::PointCloud<MapPoint>;
using ScanCloud = pcl::PointCloud<ScanPoint>;

inline void addPoint(MapCloud& cloud, const Eigen::Vector3d& p, const Eigen::Vector3d& n, std::uint32_t label) {
  MapPoint m;
  m.x = static_cast<float>(p.x()), m.y = static_cast<float>(p.y()), m.z = static_cast<float>(p.z());
  m.normal_x = static_cast<float>(n.x()), m.normal_y = static_cast<float>(n.y()),
  m.normal_z = static_cast<float>(n.z());
  m.label = label;
  m.observations = 1;
  m.planarity = 1.0F;
  cloud.push_back(m);
}

/// Samples the rectangle origin + s·u + t·v, s ∈ [0, a], t ∈ [0, b], on a grid of `step`.
inline void addRectangle(MapCloud& cloud, const Eigen::Vector3d& origin, const Eigen::Vector3d& u, double a,
                         const Eigen::Vector3d& v, double b, double step, std::uint32_t label) {
  const Eigen::Vector3d n = u.cross(v).normalized();
  for (double s = 0.0; s <= a + 1e-9; s += step)
    for (double t = 0.0; t <= b + 1e-9; t += step) addPoint(cloud, origin + s * u + t * v, n, label);
}

/// An axis-aligned-in-its-own-frame box of size (sx, sy, sz), placed by `pose`, five faces (no bottom).
inline void addBox(MapCloud& cloud, const Eigen::Isometry3d& pose, const Eigen::Vector3d& size, double step,
                   std::uint32_t label) {
  const Eigen::Matrix3d R = pose.linear();
  const Eigen::Vector3d o = pose.translation();
  const Eigen::Vector3d ex = R.col(0), ey = R.col(1), ez = R.col(2);
  addRectangle(cloud, o, ey, size.y(), ez, size.z(), step, label);                  // -x face
  addRectangle(cloud, o + size.x() * ex, ez, size.z(), ey, size.y(), step, label);  // +x face
  addRectangle(cloud, o, ez, size.z(), ex, size.x(), step, label);                  // -y face
  addRectangle(cloud, o + size.y() * ey, ex, size.x(), ez, size.z(), step, label);  // +y face
  addRectangle(cloud, o + size.z() * ez, ex, size.x(), ey, size.y(), step, label);  // top
}

inline Eigen::Isometry3d placed(double yaw_deg, const Eigen::Vector3d& at, double tilt_deg = 0.0) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(tilt_deg * M_PI / 180.0, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = at;
  return pose;
}

/// An asymmetric room (floor, three walls) with boxes in several orientations: well constrained in 6-DoF.
inline MapCloud roomScene(double step = 0.4) {
  MapCloud c;
  addRectangle(c, {-15, -11, 0}, Eigen::Vector3d::UnitX(), 32, Eigen::Vector3d::UnitY(), 23, step, 40);  // floor
  addRectangle(c, {-15, -11, 0}, Eigen::Vector3d::UnitZ(), 6, Eigen::Vector3d::UnitY(), 23, step, 50);   // wall x=-15
  addRectangle(c, {-15, -11, 0}, Eigen::Vector3d::UnitX(), 32, Eigen::Vector3d::UnitZ(), 6, step, 50);   // wall y=-11
  addRectangle(c, {-15, 12, 0}, Eigen::Vector3d::UnitZ(), 4, Eigen::Vector3d::UnitX(), 20, step, 50);  // low wall y=12
  addBox(c, placed(20, {3, 2, 0}), {4, 2, 2.5}, step, 10);
  addBox(c, placed(-35, {-6, -4, 0}), {2, 3, 1.5}, step, 10);
  addBox(c, placed(60, {8, -6, 0}, 8), {3, 1.5, 3}, step, 10);
  addBox(c, placed(5, {-3, 7, 0}), {1.5, 1.5, 4}, step, 10);
  return c;
}

/// Scattered tilted boxes on a ground plane, no walls: structure only from objects.
inline MapCloud boxFieldScene(double step = 0.35) {
  MapCloud c;
  addRectangle(c, {-20, -20, 0}, Eigen::Vector3d::UnitX(), 40, Eigen::Vector3d::UnitY(), 40, 0.7, 40);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-14, 14), yaw(-90, 90), tilt(-12, 12), size(1.0, 3.5);
  for (int i = 0; i < 14; ++i)
    addBox(c, placed(yaw(rng), {pos(rng), pos(rng), 0.0}, tilt(rng)), {size(rng), size(rng), size(rng)}, step, 10);
  return c;
}

/// A random rigid motion with rotation angle ≤ max_deg (random axis) and translation norm ≤ max_m.
inline Eigen::Isometry3d randomMotion(std::mt19937& rng, double max_deg, double max_m) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  const Eigen::Vector3d dir = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(u(rng) * max_deg * M_PI / 180.0, axis).toRotationMatrix();
  T.translation() = u(rng) * max_m * dir;
  return T;
}

/// Scan points at T⁻¹·(every `stride`-th target point): registering them with `T` is exact.
inline ScanCloud sourceFrom(const MapCloud& target, const Eigen::Isometry3d& T, int stride = 3) {
  ScanCloud out;
  const Eigen::Isometry3d inv = T.inverse();
  for (std::size_t i = 0; i < target.size(); i += static_cast<std::size_t>(stride)) {
    const Eigen::Vector3d p = inv * target[i].getVector3fMap().cast<double>();
    out.push_back(ScanPoint(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), 0.0F,
                            target[i].label, 1.0F));
  }
  return out;
}

inline double rotationErrorDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / M_PI;
}

inline Eigen::Isometry3d toIsometry(const Eigen::Matrix4f& m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix() = m.cast<double>();
  return T;
}

inline std::filesystem::path kittiScanPath(int frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.bin", frame);
  return std::filesystem::path(SWICP_SHARED_DATA_DIR) / "kitti_hdl64_6frames/sequences/00/velodyne" / name;
}

/// KITTI velodyne .bin: float32 x, y, z, remission per point.
inline ScanCloud readKittiBin(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<float> raw;
  if (in) {
    in.seekg(0, std::ios::end);
    raw.resize(static_cast<std::size_t>(in.tellg()) / sizeof(float));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size() * sizeof(float)));
  }
  ScanCloud cloud;
  cloud.reserve(raw.size() / 4);
  for (std::size_t i = 0; i + 3 < raw.size(); i += 4)
    cloud.push_back(ScanPoint(raw[i], raw[i + 1], raw[i + 2], raw[i + 3]));
  return cloud;
}

/// Keeps the first point of every voxel (input order), dropping points closer than min_range to the sensor.
template <typename PointT>
pcl::PointCloud<PointT> voxelDownsample(const pcl::PointCloud<PointT>& in, double voxel, double min_range = 0.0) {
  struct KeyHash {
    std::size_t operator()(const Eigen::Vector3i& k) const {
      return static_cast<std::size_t>(k.x()) * 73856093U ^ static_cast<std::size_t>(k.y()) * 19349663U ^
             static_cast<std::size_t>(k.z()) * 83492791U;
    }
  };
  std::unordered_map<Eigen::Vector3i, bool, KeyHash> seen;
  pcl::PointCloud<PointT> out;
  for (const PointT& p : in) {
    const Eigen::Vector3f v(p.x, p.y, p.z);
    if (!v.allFinite() || v.norm() < min_range) continue;
    const Eigen::Vector3i key = (v / static_cast<float>(voxel)).array().floor().template cast<int>();
    if (seen.emplace(key, true).second) out.push_back(p);
  }
  return out;
}

template <typename PointT>
pcl::PointCloud<PointT> transformed(const pcl::PointCloud<PointT>& in, const Eigen::Isometry3d& T) {
  pcl::PointCloud<PointT> out = in;
  for (PointT& p : out) {
    const Eigen::Vector3d q = T * Eigen::Vector3d(p.x, p.y, p.z);
    p.x = static_cast<float>(q.x()), p.y = static_cast<float>(q.y()), p.z = static_cast<float>(q.z());
  }
  return out;
}

}  // namespace swicp::test
