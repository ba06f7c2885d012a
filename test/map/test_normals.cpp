#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>

#include "map_test_util.hpp"
#include "swicp/map/voxel_map.hpp"

namespace swicp::map {
namespace {

using test::Scan;

double angleTo(const MapPoint& m, const Eigen::Vector3d& axis) {
  const Eigen::Vector3d n(m.normal_x, m.normal_y, m.normal_z);
  return std::acos(std::min(1.0, std::abs(n.normalized().dot(axis.normalized()))));
}

/// z = 0.3 x - 0.2 y + 1 sampled on a 0.25 m grid, shifted by `offset` in x.
Scan tiltedPlane(float offset, int cells = 24) {
  Scan scan;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j) {
      const float x = 0.25F * static_cast<float>(i);
      const float y = 0.25F * static_cast<float>(j);
      scan.push_back(ScanPoint(x + offset, y, 0.3F * x - 0.2F * y + 1.0F));
    }
  return scan;
}

TEST(VoxelMapNormals, PlaneNormalsAreExact) {
  VoxelMap map;
  const Scan plane = tiltedPlane(0.0F);
  map.insert(plane, 0);
  ASSERT_EQ(map.size(), plane.size());
  const Eigen::Vector3d truth(-0.3, 0.2, 1.0);
  for (const MapPoint& m : map.points()) {
    // Float coordinates (~1e-7 relative) over 0.25 m baselines allow ~1e-6 rad; 1e-3 still catches any real error.
    EXPECT_LT(angleTo(m, truth), 1e-3);
    EXPECT_GT(m.planarity, 0.999F);
    EXPECT_LT(m.curvature, 1e-5F);
    EXPECT_NEAR(Eigen::Vector3f(m.normal_x, m.normal_y, m.normal_z).norm(), 1.0F, 1e-5F);
  }
}

TEST(VoxelMapNormals, CylinderNormalsAreRadial) {
  constexpr float kRadius = 4.0F;
  constexpr float kStep = 0.2F;
  Scan scan;
  const int around = static_cast<int>(2.0F * static_cast<float>(M_PI) * kRadius / kStep);
  for (int a = 0; a < around; ++a)
    for (int h = 0; h <= 20; ++h) {
      const float phi = 2.0F * static_cast<float>(M_PI) * static_cast<float>(a) / static_cast<float>(around);
      scan.push_back(ScanPoint(kRadius * std::cos(phi), kRadius * std::sin(phi), kStep * static_cast<float>(h)));
    }
  VoxelMapConfig c;
  c.max_points_per_voxel = 100;  // a curved surface crosses voxels obliquely: up to ~40 grid points each
  VoxelMap map(c);
  map.insert(scan, 0);
  ASSERT_EQ(map.size(), scan.size());
  std::size_t checked = 0;
  for (const MapPoint& m : map.points()) {
    if (m.z < 1.0F || m.z > 3.0F) continue;  // the rim has one-sided neighbourhoods
    // The k = 10 nearest on this grid are the 3x3 block plus one of two tied points 0.4 m along the
    // circumference, which moves the centroid by ~0.04 m: a tilt of ~0.04 / R = 0.6 deg. Allow 1.5 deg.
    EXPECT_LT(angleTo(m, Eigen::Vector3d(m.x, m.y, 0.0)), 1.5 * M_PI / 180.0);
    // Sagitta of a 0.4 m chord on R = 4 m is 5 mm: almost flat, planarity near 1.
    EXPECT_GT(m.planarity, 0.9F);
    ++checked;
  }
  EXPECT_GT(checked, 1000U);
}

TEST(VoxelMapNormals, TooFewOrCollinearNeighboursGiveNoNormal) {
  Scan line;
  for (int i = 0; i < 20; ++i) line.push_back(ScanPoint(0.2F * static_cast<float>(i), 0.5F, 0.5F));
  line.push_back(ScanPoint(30.0F, 30.0F, 30.0F));  // isolated
  VoxelMap map;
  map.insert(line, 0);
  for (const MapPoint& m : map.points()) {
    EXPECT_EQ(m.normal_x, 0.0F);
    EXPECT_EQ(m.normal_y, 0.0F);
    EXPECT_EQ(m.normal_z, 0.0F);
    EXPECT_EQ(m.planarity, 0.0F);
  }
}

TEST(VoxelMapNormals, OnlyChangedNeighbourhoodsAreRecomputed) {
  VoxelMap map;
  const Scan a = tiltedPlane(0.0F);
  map.insert(a, 0);
  EXPECT_EQ(map.normalsComputed(), a.size());
  const Scan b = tiltedPlane(50.0F);
  const InsertStats sb = map.insert(b, 1);
  EXPECT_EQ(sb.normals_recomputed, b.size());  // nothing of plane a was touched

  const auto before = map.points();
  // One point 0.15 m above the centre of plane a: it changes only neighbourhoods it enters.
  const Eigen::Vector3f centre(3.0F, 3.0F, 0.3F * 3.0F - 0.2F * 3.0F + 1.0F + 0.15F);
  const InsertStats s = map.insert(test::single(centre.x(), centre.y(), centre.z()), 2);
  ASSERT_EQ(s.added, 1U);
  EXPECT_GT(s.normals_recomputed, 1U);
  EXPECT_LT(s.normals_recomputed, 20U);
  for (std::size_t i = 0; i < before.size(); ++i) {
    if ((before[i].getVector3fMap() - centre).norm() <= 1.0F) continue;
    EXPECT_EQ(before[i].getNormalVector3fMap(), map.points()[i].getNormalVector3fMap()) << i;
  }
}

/// Random points on a few planes and a sphere, so that neighbourhoods overlap in every way.
Scan structuredScene(std::uint32_t seed, float shift) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-8.0F, 8.0F);
  std::normal_distribution<float> g(0.0F, 1.0F);
  Scan scan;
  for (int i = 0; i < 1500; ++i) {
    const float x = u(rng) + shift;
    const float y = u(rng);
    scan.push_back(ScanPoint(x, y, -1.5F));             // ground
    scan.push_back(ScanPoint(x, 6.0F, 0.25F * u(rng)));  // wall
    const Eigen::Vector3f d = Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized() * 2.0F;
    scan.push_back(ScanPoint(d.x() + 3.0F, d.y(), d.z()));  // sphere
  }
  return scan;
}

TEST(VoxelMapNormals, IncrementalUpdatesMatchAFreshMap) {
  VoxelMapConfig c;
  c.max_radius = 12.0;
  VoxelMap incremental(c);
  for (std::uint32_t f = 0; f < 6; ++f) {
    incremental.insert(structuredScene(f, static_cast<float>(f)), f);
    incremental.removeFarFrom(Eigen::Vector3d(f, 0.0, 0.0));
  }
  Scan all;
  for (const MapPoint& m : incremental.points()) all.push_back(ScanPoint(m.x, m.y, m.z));
  VoxelMap fresh(c);
  fresh.insert(all, 0);
  ASSERT_EQ(fresh.size(), incremental.size());
  EXPECT_LT(incremental.normalsComputed(), 6 * 4500U);  // not everything every frame
  std::size_t with_normal = 0;
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    const MapPoint& a = incremental.points()[i];
    const MapPoint& b = fresh.points()[i];
    ASSERT_EQ(a.getVector3fMap(), b.getVector3fMap());
    // Same neighbour sets; only the floating-point summation order may differ.
    EXPECT_NEAR((a.getNormalVector3fMap() - b.getNormalVector3fMap()).norm(), 0.0F, 1e-4F) << i;
    EXPECT_NEAR(a.planarity, b.planarity, 1e-4F) << i;
    with_normal += b.planarity > 0.0F ? 1 : 0;
  }
  EXPECT_GT(with_normal, fresh.size() / 2);
}

TEST(VoxelMapNormals, ThreadCountDoesNotChangeTheResult) {
  auto build = [](std::size_t threads) {
    auto map = std::make_unique<VoxelMap>();
    map->setThreads(threads);
    for (std::uint32_t f = 0; f < 3; ++f) map->insert(structuredScene(10 + f, static_cast<float>(f)), f);
    return map->exportCloud();
  };
  const auto one = build(1);
  const auto two = build(2);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) ASSERT_EQ(std::memcmp(&one[i], &two[i], sizeof(MapPoint)), 0) << i;
}

}  // namespace
}  // namespace swicp::map
