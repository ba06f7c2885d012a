// MapCorrespondenceEstimation: exact nearest neighbours, distance bound, determinism across thread counts.
#include <gtest/gtest.h>

#include <cstring>

#include "scene_helpers.hpp"
#include "swicp/map/voxel_map.hpp"
#include "swicp/registration/map_correspondence_estimation.hpp"

namespace swicp::test {
namespace {

using Search = registration::MapCorrespondenceEstimation<ScanPoint>;

MapCloud::Ptr randomTarget(std::size_t n, unsigned seed, float extent) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  auto cloud = std::make_shared<MapCloud>();
  for (std::size_t i = 0; i < n; ++i) {
    MapPoint p;
    p.x = u(rng), p.y = u(rng), p.z = u(rng) * 0.2F;
    cloud->push_back(p);
  }
  return cloud;
}

Search::Vector3fVector randomQueries(std::size_t n, unsigned seed, float extent) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  Search::Vector3fVector q(n);
  for (auto& v : q) v = Eigen::Vector3f(u(rng), u(rng), u(rng) * 0.2F);
  return q;
}

bool bitIdentical(const pcl::Correspondences& a, const pcl::Correspondences& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].index_query != b[i].index_query || a[i].index_match != b[i].index_match ||
        std::memcmp(&a[i].distance, &b[i].distance, sizeof(float)) != 0)
      return false;
  return true;
}

TEST(MapCorrespondences, MatchesBruteForceWithinMaxDistance) {
  const auto target = randomTarget(3000, 1, 10.0F);
  const auto queries = randomQueries(1500, 2, 11.0F);
  Search search;
  search.setInputTarget(target);
  pcl::Correspondences found;
  ASSERT_TRUE(search.matchPoints(queries, 0.6, found));
  std::size_t expected = 0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    int best = -1;
    float best_sq = 0.36F;
    for (std::size_t j = 0; j < target->size(); ++j) {
      const float sq = ((*target)[j].getVector3fMap() - queries[i]).squaredNorm();
      if (sq <= best_sq) best_sq = sq, best = static_cast<int>(j);
    }
    if (best < 0) continue;
    ++expected;
    ASSERT_LT(k, found.size());
    EXPECT_EQ(found[k].index_query, static_cast<int>(i));
    EXPECT_EQ(found[k].index_match, best);
    EXPECT_NEAR(found[k].distance, best_sq, 1e-5F);
    ++k;
  }
  EXPECT_EQ(found.size(), expected);
  EXPECT_GT(expected, 100U);                   // the bound admits many ...
  EXPECT_LT(expected, queries.size() - 100U);  // ... and rejects many
}

// Every query owns its output slot and compaction runs in query order: bit-identical for any thread count.
TEST(MapCorrespondences, ThreadCountDoesNotChangeCloudResults) {
  const auto target = randomTarget(60000, 3, 40.0F);
  const auto queries = randomQueries(40000, 4, 42.0F);
  Search search;
  search.setInputTarget(target);
  pcl::Correspondences reference;
  search.setNumberOfThreads(1);
  search.matchPoints(queries, 1.0, reference);
  ASSERT_GT(reference.size(), 1000U);
  for (unsigned threads : {2U, 3U, 4U}) {
    pcl::Correspondences other;
    search.setNumberOfThreads(threads);
    search.matchPoints(queries, 1.0, other);
    EXPECT_TRUE(bitIdentical(reference, other)) << threads << " threads";
  }
}

TEST(MapCorrespondences, ThreadCountDoesNotChangeVoxelMapResults) {
  const MapCloud scene = boxFieldScene();
  auto map = std::make_shared<map::VoxelMap>();
  map->insert(sourceFrom(scene, Eigen::Isometry3d::Identity(), 1), 0);
  ASSERT_GT(map->size(), 1000U);
  std::mt19937 rng(9);
  const ScanCloud moved = transformed(sourceFrom(scene, Eigen::Isometry3d::Identity(), 2), randomMotion(rng, 3, 0.4));
  Search::Vector3fVector queries;
  for (const ScanPoint& p : moved) queries.emplace_back(p.x, p.y, p.z);
  Search search;
  search.setTargetMap(map);
  pcl::Correspondences reference;
  search.matchPoints(queries, 1.0, reference);
  ASSERT_GT(reference.size(), 1000U);
  for (const auto& c : reference) {  // the map's own answer, slot by slot
    float sq = 0.0F;
    EXPECT_EQ(map->nearest(queries[static_cast<std::size_t>(c.index_query)], 1.0F, &sq), c.index_match);
  }
  for (unsigned threads : {2U, 4U}) {
    pcl::Correspondences other;
    search.setNumberOfThreads(threads);
    search.matchPoints(queries, 1.0, other);
    EXPECT_TRUE(bitIdentical(reference, other)) << threads << " threads";
  }
}

TEST(MapCorrespondences, PclInterfaceReportsSourceIndices) {
  const auto target = randomTarget(2000, 5, 5.0F);
  auto source = std::make_shared<ScanCloud>();
  for (std::size_t i = 0; i < 200; ++i) {
    const MapPoint& t = (*target)[i * 7];
    source->push_back(ScanPoint(t.x + 0.01F, t.y, t.z));
  }
  auto subset = std::make_shared<pcl::Indices>();
  for (int i = 0; i < 200; i += 2) subset->push_back(i);
  Search search;
  search.setInputTarget(target);
  search.setInputSource(source);
  search.setIndicesSource(subset);
  pcl::Correspondences found;
  search.determineCorrespondences(found, 0.5);
  ASSERT_EQ(found.size(), subset->size());
  for (std::size_t k = 0; k < found.size(); ++k) {
    EXPECT_EQ(found[k].index_query, (*subset)[k]);
    EXPECT_EQ(found[k].index_match, (*subset)[k] * 7);
  }
  pcl::Correspondences reciprocal;
  search.determineReciprocalCorrespondences(reciprocal, 0.5);
  EXPECT_TRUE(bitIdentical(found, reciprocal));  // isolated pairs are mutual nearest neighbours
  EXPECT_NE(search.clone(), nullptr);
}

TEST(MapCorrespondences, NoTargetMeansNoMatches) {
  Search search;
  pcl::Correspondences found;
  EXPECT_FALSE(search.matchPoints(randomQueries(10, 1, 1.0F), 1.0, found));
  EXPECT_TRUE(found.empty());
}

}  // namespace
}  // namespace swicp::test
