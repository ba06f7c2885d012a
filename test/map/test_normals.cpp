#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "map_test_util.hpp"
#include "swicp/map/voxel_map.hpp"

namespace swicp::map {
namespace {

using test::Scan;

/// The tests below check what insert() and removeFarFrom() do to normals: an eager map makes them at once.
VoxelMapConfig eager() {
  VoxelMapConfig c;
  c.lazy_normals = false;
  return c;
}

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
  VoxelMap map(eager());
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
  VoxelMapConfig c = eager();
  c.max_points_per_voxel = 100;  // a curved surface crosses voxels obliquely: up to ~40 grid points each
  c.min_spacing = 0.1;           // below the 0.2 m grid step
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
  VoxelMap map(eager());
  map.insert(line, 0);
  for (const MapPoint& m : map.points()) {
    EXPECT_EQ(m.normal_x, 0.0F);
    EXPECT_EQ(m.normal_y, 0.0F);
    EXPECT_EQ(m.normal_z, 0.0F);
    EXPECT_EQ(m.planarity, 0.0F);
  }
}

/// Re-estimates a normal after every neighbourhood change: the map then equals a freshly built one.
VoxelMapConfig refreshEveryChange() {
  VoxelMapConfig c = eager();
  c.normal_refresh_changes = 1;
  return c;
}

TEST(VoxelMapNormals, OnlyChangedNeighbourhoodsAreRecomputed) {
  VoxelMapConfig c = refreshEveryChange();
  c.min_spacing = 0.1;  // the probe point below lies 0.15 m from the plane
  VoxelMap map(c);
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
    scan.push_back(ScanPoint(x, y, -1.5F));              // ground
    scan.push_back(ScanPoint(x, 6.0F, 0.25F * u(rng)));  // wall
    const Eigen::Vector3f d = Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized() * 2.0F;
    scan.push_back(ScanPoint(d.x() + 3.0F, d.y(), d.z()));  // sphere
  }
  return scan;
}

TEST(VoxelMapNormals, IncrementalUpdatesMatchAFreshMap) {
  VoxelMapConfig c = refreshEveryChange();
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

/// Index of the map point at p (exact position), or -1.
int indexAt(const VoxelMap& map, const Eigen::Vector3f& p) {
  float sq = 0.0F;
  const int i = map.nearest(p, 1e-3F, &sq);
  return i >= 0 && sq == 0.0F ? i : -1;
}

TEST(VoxelMapNormals, ThrottledNormalIsRefreshedOnceStale) {
  VoxelMapConfig c = eager();
  c.normal_refresh_changes = 3;
  VoxelMap map(c);
  map.insert(tiltedPlane(0.0F), 0);  // every point gets a normal of z = 0.3 x - 0.2 y + 1
  const Eigen::Vector3f centre(3.0F, 3.0F, 0.3F * 3.0F - 0.2F * 3.0F + 1.0F);
  const int target = indexAt(map, centre);
  ASSERT_GE(target, 0);
  const MapPoint original = map.points()[static_cast<std::size_t>(target)];
  ASSERT_GT(original.planarity, 0.0F);
  EXPECT_EQ(map.pendingChanges(static_cast<std::size_t>(target)), 0U);
  // Points 0.24 m above the plane at the centre and at two of its grid neighbours: closer to the centre
  // than its 10th neighbour (0.51 m away), farther than min_spacing from every map point. The first two
  // only count as changes; the third refreshes the normal.
  const Eigen::Vector3f offsets[] = {{0.0F, 0.0F, 0.24F}, {0.25F, 0.0F, 0.075F + 0.24F}, {0.0F, 0.25F, -0.05F + 0.24F}};
  for (std::size_t n = 0; n < 3; ++n) {
    const Eigen::Vector3f p = centre + offsets[n];
    ASSERT_EQ(map.insert(test::single(p.x(), p.y(), p.z()), static_cast<std::uint32_t>(n + 1)).added, 1U);
    const MapPoint& now = map.points()[static_cast<std::size_t>(target)];
    if (n < 2) {
      EXPECT_EQ(map.pendingChanges(static_cast<std::size_t>(target)), n + 1);
      EXPECT_EQ(now.getNormalVector3fMap(), original.getNormalVector3fMap()) << "refreshed too early, change " << n;
    } else {
      EXPECT_EQ(map.pendingChanges(static_cast<std::size_t>(target)), 0U);
      EXPECT_GT(angleTo(now, original.getNormalVector3fMap().cast<double>()), 1e-3) << "not refreshed after 3 changes";
    }
  }
  // A refreshed throttled normal equals what a map refreshing on every change computes.
  VoxelMap exact(refreshEveryChange());
  exact.insert(tiltedPlane(0.0F), 0);
  for (std::size_t n = 0; n < 3; ++n) {
    const Eigen::Vector3f p = centre + offsets[n];
    exact.insert(test::single(p.x(), p.y(), p.z()), static_cast<std::uint32_t>(n + 1));
  }
  EXPECT_EQ(exact.points()[static_cast<std::size_t>(target)].getNormalVector3fMap(),
            map.points()[static_cast<std::size_t>(target)].getNormalVector3fMap());
}

TEST(VoxelMapNormals, PointWithoutNormalIsRetriedOnEveryChange) {
  VoxelMapConfig c = eager();
  c.normal_refresh_changes = 10;  // a point with a normal would wait for 10 changes
  VoxelMap map(c);
  // Points on a small planar disc, added one per frame: the first has no normal until it has
  // min_normal_neighbours = 5 neighbours (itself included), and must get one exactly then.
  const Eigen::Vector3f first(0.5F, 0.5F, 0.5F);
  const Eigen::Vector3f ring[] = {
      {0.3F, 0.0F, 0.0F}, {0.0F, 0.3F, 0.0F}, {-0.3F, 0.0F, 0.0F}, {0.0F, -0.3F, 0.0F}, {0.25F, 0.25F, 0.0F}};
  map.insert(test::single(first.x(), first.y(), first.z()), 0);
  ASSERT_EQ(map.points()[0].planarity, 0.0F);
  for (std::size_t n = 0; n < 5; ++n) {
    const Eigen::Vector3f p = first + ring[n];
    map.insert(test::single(p.x(), p.y(), p.z()), static_cast<std::uint32_t>(n + 1));
    ASSERT_EQ(map.size(), n + 2);
    const MapPoint& m = map.points()[0];
    if (n + 2 < c.min_normal_neighbours) {
      EXPECT_EQ(m.planarity, 0.0F) << n;
    } else {
      EXPECT_GT(m.planarity, 0.9F) << n;  // the disc is flat: normal along z
      EXPECT_NEAR(std::abs(m.normal_z), 1.0F, 1e-5F) << n;
      // Estimated when the 5th point arrived; from then on it has a normal and changes only count.
      EXPECT_EQ(map.pendingChanges(0), n + 2 - c.min_normal_neighbours) << n;
    }
  }
}

TEST(VoxelMapNormals, ThrottledNormalsStayCloseToExactOnes) {
  VoxelMapConfig exact_config = refreshEveryChange();
  exact_config.max_radius = 12.0;
  VoxelMapConfig throttled_config = exact_config;
  throttled_config.normal_refresh_changes = 3;
  VoxelMap exact(exact_config);
  VoxelMap throttled(throttled_config);
  for (std::uint32_t f = 0; f < 6; ++f) {
    for (VoxelMap* map : {&exact, &throttled}) {
      map->insert(structuredScene(f, static_cast<float>(f)), f);
      map->removeFarFrom(Eigen::Vector3d(f, 0.0, 0.0));
    }
  }
  ASSERT_EQ(exact.size(), throttled.size());  // normals do not decide what is inserted
  EXPECT_LT(throttled.normalsComputed(), exact.normalsComputed());
  // A stale normal misses at most refresh - 1 = 2 changes of its 10 neighbours. This scene is a worst
  // case (every frame brings fresh random points into every neighbourhood, a real map re-observes the same
  // surfaces), yet most normals are identical and the rest tilt by a few degrees on average; a throttle
  // that stopped refreshing would leave the first frame's normals everywhere, off by tens of degrees.
  std::vector<double> degrees;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    const MapPoint& a = exact.points()[i];
    const MapPoint& b = throttled.points()[i];
    ASSERT_EQ(a.getVector3fMap(), b.getVector3fMap());
    if (a.planarity == 0.0F) continue;
    // Points without a normal are re-estimated on every change, exactly as in the exact map.
    ASSERT_GT(b.planarity, 0.0F) << i;
    const float cosine = std::min(1.0F, std::abs(a.getNormalVector3fMap().dot(b.getNormalVector3fMap())));
    degrees.push_back(std::acos(cosine) * 180.0 / M_PI);
  }
  ASSERT_GT(degrees.size(), exact.size() / 2);
  std::sort(degrees.begin(), degrees.end());
  EXPECT_EQ(degrees[degrees.size() / 2], 0.0);       // measured: 0
  EXPECT_LT(degrees[degrees.size() * 9 / 10], 3.0);  // measured: 1.7
  double sum = 0.0;
  for (const double d : degrees) sum += d;
  EXPECT_LT(sum / static_cast<double>(degrees.size()), 2.5);  // measured: 1.2
}

TEST(VoxelMapNormals, ThreadCountDoesNotChangeTheResult) {
  auto build = [](std::size_t threads) {
    auto map = std::make_unique<VoxelMap>();  // lazy: exportCloud() updates every normal
    map->setThreads(threads);
    for (std::uint32_t f = 0; f < 3; ++f) map->insert(structuredScene(10 + f, static_cast<float>(f)), f);
    return map->exportCloud();
  };
  const auto one = build(1);
  const auto two = build(2);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) ASSERT_EQ(std::memcmp(&one[i], &two[i], sizeof(MapPoint)), 0) << i;
}

TEST(VoxelMapNormals, LazyNormalsWaitForAnUpdateOfTheListedPoints) {
  VoxelMap map;  // lazy_normals by default
  const InsertStats stats = map.insert(tiltedPlane(0.0F), 0);
  EXPECT_EQ(stats.normals_recomputed, 0U);
  EXPECT_EQ(map.normalsComputed(), 0U);
  const int picked[] = {40, -1, 40, 300, static_cast<int>(map.size()) + 5};
  EXPECT_EQ(map.updateNormals(picked, 5), 2U);  // each stale point once; negative and unknown ones skipped
  EXPECT_EQ(map.updateNormals(picked, 5), 0U);  // current until the next mutation
  const Eigen::Vector3d axis(-0.3, 0.2, 1.0);
  for (const int i : {40, 300}) EXPECT_LT(angleTo(map.points()[static_cast<std::size_t>(i)], axis), 1e-4) << i;
  EXPECT_EQ(map.points()[41].planarity, 0.0F);  // not asked for: no estimate yet
  EXPECT_EQ(map.updateAllNormals(), map.size() - 2);
  for (const MapPoint& m : map.points()) EXPECT_LT(angleTo(m, axis), 1e-4);
}

TEST(VoxelMapNormals, LazyNormalsOnceUpdatedEqualEagerOnes) {
  // With a refresh after every change an eager map's normals are the current neighbourhoods' PCAs, and so
  // are a lazy map's once updated, whatever was updated in between (here: every third point each frame).
  VoxelMapConfig lazy_config = refreshEveryChange();
  lazy_config.lazy_normals = true;
  VoxelMapConfig eager_config = refreshEveryChange();
  eager_config.lazy_normals = false;
  VoxelMap lazy(lazy_config);
  VoxelMap eager(eager_config);
  for (std::uint32_t f = 0; f < 6; ++f) {
    for (VoxelMap* map : {&lazy, &eager}) {
      map->insert(structuredScene(f, static_cast<float>(f)), f);
      map->removeFarFrom(Eigen::Vector3d(f, 0.0, 0.0));
    }
    std::vector<int> some;
    for (std::size_t i = f % 3; i < lazy.size(); i += 3) some.push_back(static_cast<int>(i));
    lazy.updateNormals(some.data(), some.size());
  }
  EXPECT_LT(lazy.normalsComputed(), eager.normalsComputed());
  const auto a = lazy.exportCloud();
  const auto b = eager.exportCloud();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(std::memcmp(&a[i], &b[i], sizeof(MapPoint)), 0) << i;
}

}  // namespace
}  // namespace swicp::map
