#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <set>
#include <tuple>

#include "map_test_util.hpp"
#include "swicp/map/voxel_map.hpp"

namespace swicp::map {
namespace {

using test::randomCloud;
using test::Scan;
using test::single;

TEST(VoxelMapInsert, VoxelCapacityIsHonoured) {
  VoxelMapConfig c;
  c.max_points_per_voxel = 20;
  c.min_spacing = 0.05;
  c.reobservation_radius = 0.05;
  VoxelMap map(c);
  // 125 points on a 0.2 m lattice strictly inside voxel (0,0,0): far enough apart to pass the spacing test.
  Scan scan;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) scan.push_back(ScanPoint(0.1F + 0.2F * i, 0.1F + 0.2F * j, 0.1F + 0.2F * k));
  const InsertStats s = map.insert(scan, 0);
  EXPECT_EQ(map.size(), 20U);
  EXPECT_EQ(map.voxelCount(), 1U);
  EXPECT_EQ(s.added, 20U);
  EXPECT_EQ(s.rejected_full, 105U);
  // The kept points are the first 20 given (input order decides).
  for (std::size_t i = 0; i < 20; ++i) EXPECT_EQ(map.points()[i].getVector3fMap(), scan[i].getVector3fMap());
}

TEST(VoxelMapInsert, VoxelSizeDecidesWhichPointsShareAVoxel) {
  Scan scan = single(0.5F, 0.5F, 0.5F);
  scan.push_back(ScanPoint(1.5F, 0.5F, 0.5F));
  scan.push_back(ScanPoint(-0.5F, 0.5F, 0.5F));  // floor, not truncation: voxel -1
  VoxelMapConfig c;
  c.voxel_size = 1.0;
  VoxelMap fine(c);
  fine.insert(scan, 0);
  EXPECT_EQ(fine.voxelCount(), 3U);
  c.voxel_size = 4.0;
  c.max_points_per_voxel = 2;
  VoxelMap coarse(c);
  coarse.insert(scan, 0);
  EXPECT_EQ(coarse.voxelCount(), 2U);  // [0,4) holds the first two, [-4,0) the third
  EXPECT_EQ(coarse.size(), 3U);
}

TEST(VoxelMapInsert, MinimumSpacing) {
  VoxelMapConfig c;
  c.min_spacing = 0.1;
  VoxelMap map(c);
  Scan scan = single(0.5F, 0.5F, 0.5F);
  scan.push_back(ScanPoint(0.5F, 0.5F, 0.59F));  // 0.09 away: rejected
  scan.push_back(ScanPoint(0.5F, 0.5F, 0.62F));  // 0.12 away: kept
  const InsertStats s = map.insert(scan, 0);
  EXPECT_EQ(map.size(), 2U);
  EXPECT_EQ(s.rejected_spacing, 1U);
  // Spacing applies across voxel borders too: 0.04 apart, different voxels.
  VoxelMap border(c);
  Scan across = single(0.98F, 0.5F, 0.5F);
  across.push_back(ScanPoint(1.02F, 0.5F, 0.5F));
  border.insert(across, 0);
  EXPECT_EQ(border.size(), 1U);
}

TEST(VoxelMapInsert, NonFinitePointsAreRejected) {
  VoxelMap map;
  Scan scan = single(std::nanf(""), 0.0F, 0.0F);
  scan.push_back(ScanPoint(1.0F, std::numeric_limits<float>::infinity(), 0.0F));
  scan.push_back(ScanPoint(1.0F, 1.0F, 1.0F));
  scan.push_back(ScanPoint(3e9F, 0.0F, 0.0F));  // its voxel index would overflow int32
  const InsertStats s = map.insert(scan, 0);
  EXPECT_EQ(s.rejected_invalid, 3U);
  EXPECT_EQ(map.size(), 1U);
  EXPECT_EQ(map.nearest(Eigen::Vector3f(3e9F, 0.0F, 0.0F), 1e10F, nullptr), -1);
  EXPECT_EQ(map.nearest(Eigen::Vector3f(1.0F, 1.0F, 1.0F), 1e30F, nullptr), 0);
}

TEST(VoxelMapInsert, ObservationsCountFramesNotHits) {
  VoxelMap map;
  const Scan scan = randomCloud(300, 10.0F, 1);
  constexpr std::uint32_t kFrames = 6;
  for (std::uint32_t f = 0; f < kFrames; ++f) {
    map.insert(scan, f);
    map.insert(scan, f);  // the same frame again: no extra count
  }
  const std::size_t n = map.size();
  ASSERT_GT(n, 250U);
  for (const MapPoint& m : map.points()) {
    EXPECT_EQ(m.observations, kFrames);
    EXPECT_EQ(m.last_seen, kFrames - 1);
  }
  EXPECT_EQ(map.size(), n);
}

TEST(VoxelMapInsert, NearbyScanPointReobservesEvenWhenAdded) {
  VoxelMap map;  // min_spacing 0.2, reobservation_radius 0.5
  map.insert(single(0.5F, 0.5F, 0.5F), 0);
  const InsertStats s = map.insert(single(0.5F, 0.5F, 0.8F), 1);  // 0.3 away: added and re-observes
  EXPECT_EQ(s.added, 1U);
  EXPECT_EQ(s.reobserved, 1U);
  EXPECT_EQ(map.points()[0].observations, 2U);
  EXPECT_EQ(map.points()[1].observations, 1U);
  map.insert(single(3.5F, 0.5F, 0.5F), 2);  // far away: nobody re-observed
  EXPECT_EQ(map.points()[0].observations, 2U);
  EXPECT_EQ(map.points()[0].last_seen, 1U);
}

TEST(VoxelMapInsert, LabelFusionAcrossFrames) {
  VoxelMap map;
  for (std::uint32_t f = 0; f < 9; ++f) map.insert(single(0.5F, 0.5F, 0.5F, 40, 0.8F), f);
  map.insert(single(0.5F, 0.5F, 0.52F, 10, 0.99F), 9);  // one confident wrong label
  ASSERT_EQ(map.size(), 1U);
  const MapPoint& m = map.points()[0];
  EXPECT_EQ(m.label, 40U);
  EXPECT_NEAR(m.probability, 9 * 0.8F / 10.0F, 1e-6F);
  EXPECT_EQ(m.observations, 10U);
  // Persistent contrary evidence does win eventually: 0.99 * n > 9 * 0.8 = 7.2 once n = 8.
  for (std::uint32_t f = 10; f < 16; ++f) map.insert(single(0.5F, 0.5F, 0.52F, 10, 0.99F), f);
  EXPECT_EQ(map.points()[0].label, 40U);  // n = 7
  map.insert(single(0.5F, 0.5F, 0.52F, 10, 0.99F), 16);
  EXPECT_EQ(map.points()[0].label, 10U);  // n = 8
  EXPECT_NEAR(map.points()[0].probability, 8 * 0.99F / 17.0F, 1e-5F);
}

std::set<std::tuple<float, float, float>> positions(const pcl::PointCloud<MapPoint>& cloud) {
  std::set<std::tuple<float, float, float>> s;
  for (const auto& p : cloud) s.emplace(p.x, p.y, p.z);
  return s;
}

TEST(VoxelMapRemove, RemovesExactlyWhatLiesBeyondTheRadius) {
  VoxelMapConfig c;
  c.max_radius = 40.0;
  VoxelMap map(c);
  map.insert(randomCloud(20000, 60.0F, 7), 0);
  const auto before = positions(map.points());
  const Eigen::Vector3d center(10.3, -4.1, 2.2);
  const std::size_t removed = map.removeFarFrom(center);

  std::set<std::tuple<float, float, float>> expected;
  const Eigen::Vector3f cf = center.cast<float>();
  for (const auto& [x, y, z] : before) {
    if ((Eigen::Vector3f(x, y, z) - cf).squaredNorm() <= 40.0F * 40.0F) expected.emplace(x, y, z);
  }
  EXPECT_EQ(positions(map.points()), expected);
  EXPECT_EQ(removed, before.size() - expected.size());
  EXPECT_GT(removed, 0U);
  // The index stays consistent: every point is its own nearest neighbour.
  for (std::size_t i = 0; i < map.size(); ++i) {
    float sq = -1.0F;
    ASSERT_EQ(map.nearest(map.points()[i].getVector3fMap(), 0.01F, &sq), static_cast<int>(i));
    EXPECT_EQ(sq, 0.0F);
  }
  EXPECT_EQ(map.removeFarFrom(center), 0U);
}

void expectIdentical(const pcl::PointCloud<MapPoint>& a, const pcl::PointCloud<MapPoint>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::memcmp(&a[i], &b[i], sizeof(MapPoint)), 0) << "point " << i;
  }
}

TEST(VoxelMapExport, SameInsertsGiveIdenticalExports) {
  VoxelMapConfig c;
  c.max_radius = 15.0;
  auto build = [&] {
    auto map = std::make_unique<VoxelMap>(c);
    for (std::uint32_t f = 0; f < 5; ++f) {
      Scan scan = randomCloud(3000, 12.0F, 100 + f);
      for (auto& p : scan) {
        p.x += static_cast<float>(f);
        p.label = f % 3;
        p.probability = 0.5F + 0.1F * static_cast<float>(f);
      }
      map->insert(scan, f);
      map->removeFarFrom(Eigen::Vector3d(f, 0.0, 0.0));
    }
    return map;
  };
  const auto a = build();
  const auto b = build();
  expectIdentical(a->exportCloud(), b->exportCloud());
  EXPECT_EQ(a->exportCloud().size(), a->size());
  // Export is sorted by voxel, so it does not depend on the order points were stored in.
  const auto exported = a->exportCloud();
  const float inv = 1.0F / static_cast<float>(c.voxel_size);
  for (std::size_t i = 1; i < exported.size(); ++i) {
    const auto& p = exported[i - 1];
    const auto& q = exported[i];
    EXPECT_FALSE(voxelOf(q.x, q.y, q.z, inv) < voxelOf(p.x, p.y, p.z, inv));
  }
}

}  // namespace
}  // namespace swicp::map
