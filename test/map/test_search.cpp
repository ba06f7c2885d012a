#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <thread>

#include <pcl/kdtree/kdtree_flann.h>

#include "map_test_util.hpp"
#include "swicp/map/voxel_map.hpp"

namespace swicp::map {
namespace {

using Queries = std::vector<Eigen::Vector3f, Eigen::aligned_allocator<Eigen::Vector3f>>;

Queries randomQueries(std::size_t n, float half_extent, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-half_extent, half_extent);
  Queries q;
  for (std::size_t i = 0; i < n; ++i) q.emplace_back(u(rng), u(rng), u(rng));
  return q;
}

/// Brute force, with nearest()'s documented tie rule (lower index).
int bruteNearest(const pcl::PointCloud<MapPoint>& cloud, const Eigen::Vector3f& q, float max_dist, float& sq) {
  int best = -1;
  float best_sq = max_dist * max_dist;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float d = (cloud[i].getVector3fMap() - q).squaredNorm();
    if (d < best_sq || (d == best_sq && best < 0)) {
      best_sq = d;
      best = static_cast<int>(i);
    }
  }
  sq = best_sq;
  return best;
}

class NearestVsBruteForce : public ::testing::TestWithParam<std::tuple<double, float>> {};

TEST_P(NearestVsBruteForce, SameAnswer) {
  const auto [voxel_size, max_dist] = GetParam();
  VoxelMapConfig c;
  c.voxel_size = voxel_size;
  c.min_spacing = 0.05 * voxel_size;
  c.reobservation_radius = 0.5 * voxel_size;
  c.normal_radius = voxel_size;
  VoxelMap map(c);
  map.insert(test::randomCloud(4000, 10.0F, 3), 0);
  std::size_t found = 0;
  for (const auto& q : randomQueries(1500, 12.0F, 4)) {
    float sq = -1.0F;
    float brute_sq = -1.0F;
    const int got = map.nearest(q, max_dist, &sq);
    const int expected = bruteNearest(map.points(), q, max_dist, brute_sq);
    if (expected < 0) {
      // Only a point exactly at the (float) boundary could be ambiguous; none is within max_dist here.
      EXPECT_EQ(got, -1);
      EXPECT_EQ(sq, -1.0F);  // untouched
      continue;
    }
    ++found;
    ASSERT_GE(got, 0);
    // Distances computed in a different order may differ in the last bit; the point must be the same
    // unless two points are equally near.
    EXPECT_NEAR(sq, brute_sq, 1e-5F * std::max(1.0F, brute_sq));
    if (got != expected) {
      EXPECT_NEAR((map.points()[got].getVector3fMap() - q).squaredNorm(), brute_sq, 1e-5F);
    }
  }
  EXPECT_GT(found, 0U);
}

INSTANTIATE_TEST_SUITE_P(VoxelMapSearch, NearestVsBruteForce,
                         ::testing::Values(std::make_tuple(1.0, 0.3F), std::make_tuple(1.0, 1.0F),
                                           std::make_tuple(1.0, 2.5F), std::make_tuple(0.5, 1.7F),
                                           std::make_tuple(0.5, 3.0F), std::make_tuple(1.0, 1000.0F)));

TEST(VoxelMapSearch, EmptyMapAndBadQueries) {
  VoxelMap map;
  float sq = 7.0F;
  EXPECT_EQ(map.nearest(Eigen::Vector3f::Zero(), 1.0F, &sq), -1);
  EXPECT_EQ(map.kdtree(), nullptr);
  map.insert(test::single(0.5F, 0.5F, 0.5F), 0);
  EXPECT_EQ(map.nearest(Eigen::Vector3f(std::nanf(""), 0.0F, 0.0F), 1.0F, &sq), -1);
  EXPECT_EQ(map.nearest(Eigen::Vector3f(0.5F, 0.5F, 0.5F), -1.0F, &sq), -1);
  EXPECT_EQ(map.nearest(Eigen::Vector3f(0.5F, 0.5F, 0.5F), std::numeric_limits<float>::quiet_NaN(), &sq), -1);
  EXPECT_EQ(sq, 7.0F);
  EXPECT_EQ(map.nearest(Eigen::Vector3f(0.5F, 0.5F, 0.6F), 0.2F, nullptr), 0);
}

TEST(VoxelMapSearch, KdTreeAgreesAndFollowsTheMap) {
  VoxelMap map;
  map.insert(test::randomCloud(3000, 10.0F, 5), 0);
  auto tree = map.kdtree();
  ASSERT_NE(tree, nullptr);
  EXPECT_EQ(tree, map.kdtree());  // cached while the map is unchanged
  std::vector<int> idx(1);
  std::vector<float> d(1);
  for (const auto& q : randomQueries(300, 10.0F, 6)) {
    MapPoint p;
    p.x = q.x();
    p.y = q.y();
    p.z = q.z();
    ASSERT_EQ(tree->nearestKSearch(p, 1, idx, d), 1);
    float sq = 0.0F;
    ASSERT_GE(map.nearest(q, 1e3F, &sq), 0);
    EXPECT_NEAR(sq, d[0], 1e-5F * std::max(1.0F, d[0]));
  }
  map.insert(test::single(100.0F, 0.0F, 0.0F), 1);
  auto rebuilt = map.kdtree();
  EXPECT_NE(rebuilt, tree);
  EXPECT_EQ(rebuilt->getInputCloud()->size(), map.size());
  EXPECT_EQ(tree->getInputCloud()->size(), map.size() - 1);  // the old snapshot is unaffected
}

TEST(VoxelMapSearch, ConcurrentQueriesMatchSerial) {
  VoxelMap map;
  map.insert(test::randomCloud(5000, 10.0F, 8), 0);
  const Queries queries = randomQueries(4000, 11.0F, 9);
  std::vector<int> serial;
  std::vector<float> serial_sq;
  map.nearestBatch(queries, 1.0F, serial, serial_sq);
  std::vector<int> parallel(queries.size(), -2);
  auto work = [&](std::size_t begin) {
    for (std::size_t i = begin; i < queries.size(); i += 2) {
      parallel[i] = map.nearest(queries[i], 1.0F, nullptr);
      (void)map.kdtree();  // concurrent lazy build is safe too
    }
  };
  std::thread t0(work, 0);
  std::thread t1(work, 1);
  t0.join();
  t1.join();
  EXPECT_EQ(parallel, serial);
}

/// The cached batch against the plain one, bit for bit, on the same queries.
void expectCachedEqualsPlain(const VoxelMap& map, const Queries& queries, float max_dist, VoxelMap::QueryCache& cache,
                             const char* what) {
  std::vector<int> plain(queries.size());
  std::vector<float> plain_sq(queries.size(), -1.0F);
  std::vector<int> cached(queries.size(), -2);
  std::vector<float> cached_sq(queries.size(), -1.0F);
  map.nearestBatch(queries.data(), queries.size(), max_dist, plain.data(), plain_sq.data());
  map.nearestBatch(queries.data(), queries.size(), max_dist, cached.data(), cached_sq.data(), cache);
  ASSERT_EQ(cached, plain) << what;
  for (std::size_t i = 0; i < queries.size(); ++i)
    ASSERT_EQ(cached_sq[i], plain_sq[i]) << what << ", query " << i;  // untouched where none: both -1
}

Queries moved(const Queries& queries, float step, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-step, step);
  Queries out = queries;
  for (auto& q : out) q += Eigen::Vector3f(u(rng), u(rng), u(rng));
  return out;
}

// ICP's pattern: the same queries moved a little, then a lot, then a map change, then another map.
TEST(VoxelMapSearch, CachedBatchEqualsThePlainOneThroughMovesAndMapChanges) {
  VoxelMapConfig c;
  c.min_spacing = 0.05;
  VoxelMap map(c);
  map.insert(test::randomCloud(6000, 8.0F, 21), 0);
  VoxelMap::QueryCache cache;
  Queries queries = randomQueries(3000, 9.0F, 22);
  queries[7] = Eigen::Vector3f(std::nanf(""), 0.0F, 0.0F);  // never found, never poisons the cache
  queries[8] = Eigen::Vector3f(5e6F, 0.0F, 0.0F);           // beyond what a map can hold
  for (int step = 0; step < 6; ++step) {
    queries = moved(queries, step < 4 ? 0.01F : 0.3F, 30 + static_cast<std::uint32_t>(step));
    expectCachedEqualsPlain(map, queries, 0.4F, cache, "moved");
  }
  expectCachedEqualsPlain(map, queries, 0.2F, cache, "a smaller distance");
  expectCachedEqualsPlain(map, queries, 0.6F, cache, "a larger distance");
  // Beyond a voxel the slack stops growing with the distance (at a fifth of a voxel): moves within
  // it are served from the cache, larger ones gather anew; either way the answers are the plain ones.
  for (int step = 0; step < 4; ++step) {
    queries = moved(queries, step < 2 ? 0.01F : 0.3F, 40 + static_cast<std::uint32_t>(step));
    expectCachedEqualsPlain(map, queries, 1.8F, cache, "moved, at 1.8 voxels");
  }
  expectCachedEqualsPlain(map, queries, 5.0F, cache, "a distance too large to cache");
  // Points added right at some queries: the cache gathered before must not hide them.
  test::Scan at_queries;
  for (std::size_t i = 0; i < queries.size(); i += 10)
    if (queries[i].allFinite() && queries[i].norm() < 1e3F)
      at_queries.push_back(ScanPoint(queries[i].x(), queries[i].y(), queries[i].z()));
  map.insert(at_queries, 1);
  expectCachedEqualsPlain(map, queries, 0.4F, cache, "after an insert");
  VoxelMapConfig cropping = c;
  cropping.max_radius = 20.0;
  VoxelMap cropped(cropping);
  cropped.insert(test::randomCloud(6000, 8.0F, 21), 0);
  expectCachedEqualsPlain(cropped, queries, 0.4F, cache, "a cropping map");
  cropped.removeFarFrom(Eigen::Vector3d(25.0, 0.0, 0.0));  // keeps the points beyond x = 5 m
  expectCachedEqualsPlain(cropped, queries, 0.4F, cache, "after a crop");
  map.clear();
  map.insert(test::randomCloud(6000, 8.0F, 23), 2);
  expectCachedEqualsPlain(map, queries, 0.4F, cache, "after clear and refill");
  // A grid queried at its cell centres: every answer is a tie of eight points at one distance.
  VoxelMap grid(c);
  test::Scan lattice;
  Queries centres;
  for (int x = 0; x < 12; ++x)
    for (int y = 0; y < 12; ++y)
      for (int z = 0; z < 4; ++z) {
        lattice.push_back(ScanPoint(0.25F * x, 0.25F * y, 0.25F * z));
        centres.emplace_back(0.25F * x + 0.125F, 0.25F * y + 0.125F, 0.25F * z + 0.125F);
      }
  grid.insert(lattice, 0);
  VoxelMap::QueryCache grid_cache;
  for (int step = 0; step < 3; ++step) expectCachedEqualsPlain(grid, centres, 0.3F, grid_cache, "grid ties");
  VoxelMap other(c);
  other.insert(test::randomCloud(6000, 8.0F, 24), 0);
  expectCachedEqualsPlain(other, queries, 0.4F, cache, "another map");
  EXPECT_NE(other.revision(), map.revision());
}

}  // namespace
}  // namespace swicp::map
