// bench_registration: the pieces of one registration on a KITTI-size scan against a local map, and
// the whole alignment next to PCL's IterativeClosestPointWithNormals on the same data.
//
// Data: six real HDL-64E scans (~124k points). The local map is a VoxelMap of scans 0-4 placed with
// their scan-to-scan poses (computed once at start-up); scan 5, downsampled to 0.8 m voxels as the
// pipeline does, is registered to it from a constant-velocity guess.
#include <benchmark/benchmark.h>

// GCC 12 reports -Warray-bounds inside Eigen's Umeyama (pulled in by PCL's ICP) at -O2; not our code.
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <pcl/registration/icp.h>

#include <cstdio>
#include <optional>

#include "scene_helpers.hpp"
#include "swicp/map/voxel_map.hpp"
#include "swicp/registration/semantic_icp.hpp"
#include "swicp/registration/target_normals.hpp"
#include "swicp/registration/weighted_point_to_plane.hpp"

namespace {

using namespace swicp;
using namespace swicp::test;

constexpr double kSourceVoxel = 0.8;
constexpr double kMinRange = 3.0;
constexpr double kMaxCorrespondence = 1.0;
constexpr int kMaxIterations = 30;

/// docs/performance.md's registration numbers were measured with 1e-5 m / 1e-5 rad tolerances and a 1e-3
/// degeneracy threshold (SemanticICP's defaults then); PCL's ICP below gets the same tolerances.
void useBenchSettings(SemanticICP<>& icp) {
  icp.setConvergenceTolerances(1e-5, 1e-5);
  icp.setDegeneracyThreshold(1e-3);
}

struct Fixture {
  std::shared_ptr<map::VoxelMap> map;
  MapCloud::Ptr map_cloud;  // the map's points as a plain cloud (with the map's normals)
  std::shared_ptr<ScanCloud> source;
  std::size_t raw_points = 0;
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();  // constant velocity from frames 3 -> 4
};

Eigen::Isometry3d alignOnce(SemanticICP<>& icp, const ScanCloud& source, const Eigen::Isometry3d& guess) {
  icp.setInputSource(std::make_shared<ScanCloud>(source));
  ScanCloud out;
  icp.align(out, guess.matrix().cast<float>());
  return toIsometry(icp.getFinalTransformation());
}

std::optional<Fixture> buildFixture() {
  if (!std::filesystem::exists(kittiScanPath(5))) return std::nullopt;
  Fixture f;
  f.map = std::make_shared<map::VoxelMap>();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity(), velocity = Eigen::Isometry3d::Identity();
  for (int k = 0; k <= 5; ++k) {
    const ScanCloud raw = readKittiBin(kittiScanPath(k));
    const ScanCloud sparse = voxelDownsample(raw, kSourceVoxel, kMinRange);
    if (k == 5) {
      f.raw_points = raw.size();
      f.source = std::make_shared<ScanCloud>(sparse);
      f.guess = pose * velocity;
      break;
    }
    if (k > 0) {  // scan-to-map tracking to place the scan
      SemanticICP<> icp;
      useBenchSettings(icp);
      icp.setMaxCorrespondenceDistance(2.0);
      icp.setTargetMap(f.map);
      const Eigen::Isometry3d coarse = alignOnce(icp, sparse, pose * velocity);
      icp.setMaxCorrespondenceDistance(0.5);
      const Eigen::Isometry3d fine = alignOnce(icp, sparse, coarse);
      velocity = pose.inverse() * fine;
      pose = fine;
    }
    f.map->insert(transformed(voxelDownsample(raw, 0.2, kMinRange), pose), static_cast<std::uint32_t>(k));
  }
  f.map_cloud = std::make_shared<MapCloud>(f.map->points());
  return f;
}

const Fixture* fixture() {
  static const std::optional<Fixture> f = buildFixture();
  return f ? &*f : nullptr;
}

#define REQUIRE_FIXTURE(state)                                                   \
  const Fixture* fx = fixture();                                                 \
  if (fx == nullptr) {                                                           \
    (state).SkipWithError("KITTI scans not found under " SWICP_SHARED_DATA_DIR); \
    return;                                                                      \
  }

registration::MapCorrespondenceEstimation<>::Vector3fVector guessedQueries(const Fixture& f) {
  registration::MapCorrespondenceEstimation<>::Vector3fVector q;
  for (const ScanPoint& p : *f.source) q.push_back((f.guess * p.getVector3fMap().cast<double>()).cast<float>());
  return q;
}

void BM_KdTreeBuild(benchmark::State& state) {
  REQUIRE_FIXTURE(state);
  for (auto _ : state) {
    pcl::search::KdTree<MapPoint> tree;
    tree.setInputCloud(fx->map_cloud);
    benchmark::DoNotOptimize(tree);
  }
  state.counters["map_points"] = static_cast<double>(fx->map_cloud->size());
}
BENCHMARK(BM_KdTreeBuild)->Unit(benchmark::kMillisecond)->UseRealTime();

// range(0): threads; range(1): 0 = VoxelMap index, 1 = KD-tree over the map cloud.
void BM_CorrespondenceSearch(benchmark::State& state) {
  REQUIRE_FIXTURE(state);
  registration::MapCorrespondenceEstimation<> search;
  if (state.range(1) == 0)
    search.setTargetMap(fx->map);
  else
    search.setInputTarget(fx->map_cloud);
  search.setNumberOfThreads(static_cast<unsigned>(state.range(0)));
  const auto queries = guessedQueries(*fx);
  pcl::Correspondences found;
  search.matchPoints(queries, kMaxCorrespondence, found);  // builds the KD-tree outside the loop
  for (auto _ : state) {
    search.matchPoints(queries, kMaxCorrespondence, found);
    benchmark::DoNotOptimize(found.data());
  }
  state.counters["queries"] = static_cast<double>(queries.size());
  state.counters["matched"] = static_cast<double>(found.size());
}
BENCHMARK(BM_CorrespondenceSearch)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "kdtree"})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

void BM_Estimation(benchmark::State& state) {
  REQUIRE_FIXTURE(state);
  registration::MapCorrespondenceEstimation<> search;
  search.setTargetMap(fx->map);
  const auto queries = guessedQueries(*fx);
  pcl::Correspondences found;
  search.matchPoints(queries, kMaxCorrespondence, found);
  ScanCloud moved;
  for (const auto& q : queries) moved.push_back(ScanPoint(q.x(), q.y(), q.z()));
  registration::WeightedPointToPlaneEstimation<ScanPoint, MapPoint> estimator;
  estimator.setMaxIterations(1);  // what SemanticICP does per iteration
  Eigen::Matrix4f M;
  for (auto _ : state) {
    estimator.estimateRigidTransformation(moved, fx->map->points(), found, M);
    benchmark::DoNotOptimize(M);
  }
  state.counters["correspondences"] = static_cast<double>(found.size());
}
BENCHMARK(BM_Estimation)->Unit(benchmark::kMicrosecond)->UseRealTime();

// range(0): threads; range(1): 0 = VoxelMap target, 1 = plain cloud target (KD-tree built once, outside).
void BM_AlignSemanticIcp(benchmark::State& state) {
  REQUIRE_FIXTURE(state);
  SemanticICP<> icp;
  useBenchSettings(icp);
  icp.setNumberOfThreads(static_cast<unsigned>(state.range(0)));
  icp.setMaxCorrespondenceDistance(kMaxCorrespondence);
  icp.setMaximumIterations(kMaxIterations);
  if (state.range(1) == 0)
    icp.setTargetMap(fx->map);
  else
    icp.setInputTarget(fx->map_cloud);
  icp.setInputSource(fx->source);
  ScanCloud out;
  for (auto _ : state) {
    icp.align(out, fx->guess.matrix().cast<float>());
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["iterations"] = icp.report().iterations;
  state.counters["source_points"] = static_cast<double>(fx->source->size());
  state.counters["raw_points"] = static_cast<double>(fx->raw_points);
  state.counters["rms_m"] = icp.report().rms_residual;
  state.counters["step_m"] = (toIsometry(icp.getFinalTransformation()).translation() - fx->guess.translation()).norm();
}
BENCHMARK(BM_AlignSemanticIcp)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "kdtree"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

pcl::PointCloud<pcl::PointNormal>::Ptr asPointNormal(const MapCloud& in) {
  auto out = std::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  for (const MapPoint& m : in) {
    if (!registration::hasUsableNormal(m)) continue;  // PCL's LLS would divide by nothing there
    pcl::PointNormal p;
    p.getVector3fMap() = m.getVector3fMap();
    p.getNormalVector3fMap() = m.getNormalVector3fMap();
    out->push_back(p);
  }
  return out;
}

// PCL's point-to-plane ICP with the same source, target points (those with normals), guess, matching
// distance and iteration cap. Its target KD-tree is built once outside the loop and handed over with
// force_no_recompute, so neither side pays for a tree per alignment. PCL is single-threaded here.
void BM_AlignPclIcpWithNormals(benchmark::State& state) {
  REQUIRE_FIXTURE(state);
  const auto target = asPointNormal(*fx->map_cloud);
  auto source = std::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  for (const ScanPoint& p : *fx->source) {
    pcl::PointNormal q;
    q.getVector3fMap() = p.getVector3fMap();
    q.normal_x = q.normal_y = q.normal_z = 0.0F;
    source->push_back(q);
  }
  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointNormal>>();
  tree->setInputCloud(target);
  struct Icp : pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> {
    int iterations() const { return nr_iterations_; }
  } icp;
  icp.setSearchMethodTarget(tree, true);
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setMaxCorrespondenceDistance(kMaxCorrespondence);
  icp.setMaximumIterations(kMaxIterations);
  icp.setTransformationEpsilon(1e-10);                // PCL: squared translation, as useBenchSettings' 1e-5 m
  icp.setTransformationRotationEpsilon(1.0 - 5e-11);  // cos(1e-5 rad)
  pcl::PointCloud<pcl::PointNormal> out;
  for (auto _ : state) {
    icp.align(out, fx->guess.matrix().cast<float>());
    benchmark::DoNotOptimize(out.data());
  }
  SemanticICP<> ours;
  useBenchSettings(ours);
  ours.setMaxCorrespondenceDistance(kMaxCorrespondence);
  ours.setMaximumIterations(kMaxIterations);
  ours.setTargetMap(fx->map);
  const Eigen::Isometry3d mine = alignOnce(ours, *fx->source, fx->guess);
  const Eigen::Isometry3d theirs = toIsometry(icp.getFinalTransformation());
  state.counters["converged"] = icp.hasConverged() ? 1 : 0;
  state.counters["iterations"] = icp.iterations();
  state.counters["diff_to_semantic_m"] = (mine.translation() - theirs.translation()).norm();
  state.counters["diff_to_semantic_deg"] = rotationErrorDeg(mine.linear(), theirs.linear());
}
BENCHMARK(BM_AlignPclIcpWithNormals)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
