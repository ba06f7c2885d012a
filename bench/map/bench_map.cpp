// VoxelMap costs on KITTI HDL-64E geometry: insertion (with normal updates), cropping, and the two
// nearest-neighbour strategies — the voxel-hash search the map uses versus KD-trees (PCL's
// KdTreeFLANN rebuilt per frame, and a FLANN randomised kd-tree grown with addPoints).
//
// The map is built from 30 pseudo-frames: the six real scans in turn, each shifted 0.72 m further
// along x (the scans move ~0.7 m per frame and have no trustworthy poses), downsampled to 0.5 m as
// the pipeline's map subset. Queries are a 1.0 m subset of the last scan, offset by 0.1 m as a
// constant-velocity prediction would be. Without the data set, a synthetic street scene is used.
#include <benchmark/benchmark.h>

#include <ctime>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>
#include <unordered_set>

#include <flann/flann.hpp>
#include <pcl/kdtree/kdtree_flann.h>

#include "swicp/map/voxel_map.hpp"

namespace {

using swicp::MapPoint;
using swicp::ScanPoint;
using swicp::map::VoxelMap;
using Scan = pcl::PointCloud<ScanPoint>;
using Queries = std::vector<Eigen::Vector3f, Eigen::aligned_allocator<Eigen::Vector3f>>;

constexpr int kFrames = 30;
constexpr float kStep = 0.72F;

Scan readBin(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  float v[4];
  Scan scan;
  while (in.read(reinterpret_cast<char*>(v), sizeof(v))) scan.push_back(ScanPoint(v[0], v[1], v[2], v[3]));
  return scan;
}

Scan syntheticScan(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-60.0F, 60.0F);
  Scan scan;
  for (int i = 0; i < 40000; ++i) {
    const float x = u(rng);
    scan.push_back(ScanPoint(x, u(rng), -1.7F));
    scan.push_back(ScanPoint(x, 8.0F, 0.05F * u(rng)));
    scan.push_back(ScanPoint(x, -8.0F, 0.05F * u(rng)));
  }
  return scan;
}

/// First point per cell, as a label-preserving voxel filter would keep it.
Scan downsample(const Scan& scan, float cell, float max_range) {
  std::unordered_set<swicp::map::VoxelKey, swicp::map::VoxelKeyHash> seen;
  Scan out;
  for (const auto& p : scan) {
    if (!std::isfinite(p.x) || p.getVector3fMap().norm() > max_range) continue;
    if (seen.insert(swicp::map::voxelOf(p.x, p.y, p.z, 1.0F / cell)).second) out.push_back(p);
  }
  return out;
}

struct Data {
  std::vector<Scan> raw;         // the (real or synthetic) scans
  std::vector<Scan> map_frames;  // 0.5 m subsets, shifted into the world frame, one per pseudo-frame
  Queries queries;               // 1.0 m subset of the last pseudo-frame, mispredicted by 0.1 m
  bool real = false;
};

const Data& data() {
  static const Data d = [] {
    Data out;
    const std::filesystem::path dir =
        std::filesystem::path(SWICP_SHARED_DATA_DIR) / "kitti_hdl64_6frames/sequences/00/velodyne";
    for (int i = 0; i < 6; ++i) {
      const auto file = dir / ("00000" + std::to_string(i) + ".bin");
      if (std::filesystem::exists(file)) out.raw.push_back(readBin(file));
    }
    out.real = out.raw.size() == 6;
    if (!out.real) {
      out.raw.clear();
      for (std::uint32_t i = 0; i < 6; ++i) out.raw.push_back(syntheticScan(i));
    }
    for (int f = 0; f < kFrames; ++f) {
      Scan s = downsample(out.raw[static_cast<std::size_t>(f % 6)], 0.5F, 100.0F);
      for (auto& p : s) p.x += kStep * static_cast<float>(f);
      out.map_frames.push_back(std::move(s));
    }
    const Scan q = downsample(out.raw[(kFrames - 1) % 6], 1.0F, 100.0F);
    for (const auto& p : q) out.queries.emplace_back(p.x + kStep * (kFrames - 1) + 0.1F, p.y + 0.05F, p.z);
    return out;
  }();
  return d;
}

/// CPU time of this thread: the machine is shared, so wall time would measure the neighbours' load.
double threadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

Eigen::Vector3d framePosition(int f) { return {kStep * static_cast<double>(f), 0.0, 0.0}; }

/// The map benchmarks measure what insert() and removeFarFrom() cost with their normal updates, so they
/// use an eager map; the odometry's lazy map moves that work to the points the registration matches.
swicp::map::VoxelMapConfig eagerConfig() {
  swicp::map::VoxelMapConfig config;
  config.lazy_normals = false;
  return config;
}

/// The map after `frames` pseudo-frames, each inserted and then cropped around its position.
std::unique_ptr<VoxelMap> buildMap(int frames, const swicp::map::VoxelMapConfig& config = eagerConfig()) {
  auto map = std::make_unique<VoxelMap>(config);
  for (int f = 0; f < frames; ++f) {
    map->insert(data().map_frames[static_cast<std::size_t>(f)], static_cast<std::uint32_t>(f));
    map->removeFarFrom(framePosition(f));
  }
  return map;
}

const VoxelMap& fullMap() {
  static const std::unique_ptr<VoxelMap> map = buildMap(kFrames);
  return *map;
}

void describe(benchmark::State& state) {
  std::size_t with_normal = 0;
  for (const auto& m : fullMap().points()) with_normal += m.planarity > 0.0F ? 1 : 0;
  state.counters["with_normal"] = static_cast<double>(with_normal) / static_cast<double>(fullMap().size());
  state.counters["map_points"] = static_cast<double>(fullMap().size());
  state.counters["real_data"] = data().real ? 1.0 : 0.0;
}

// ---- insertion and cropping ----------------------------------------------------------------------

/// One steady-state frame: insert a 0.5 m scan subset into the 29-frame map, then crop (thread CPU time).
void BM_InsertFrame(benchmark::State& state) {
  swicp::map::InsertStats stats;
  std::size_t removed = 0;
  for (auto _ : state) {
    auto map = buildMap(kFrames - 1);
    map->setThreads(static_cast<std::size_t>(state.range(0)));
    const double t0 = threadSeconds();
    stats = map->insert(data().map_frames.back(), kFrames - 1);
    removed = map->removeFarFrom(framePosition(kFrames - 1));
    state.SetIterationTime(threadSeconds() - t0);
  }
  describe(state);
  state.counters["scan_points"] = static_cast<double>(data().map_frames.back().size());
  state.counters["added"] = static_cast<double>(stats.added);
  state.counters["reobserved"] = static_cast<double>(stats.reobserved);
  state.counters["normals_recomputed"] = static_cast<double>(stats.normals_recomputed);
  state.counters["removed"] = static_cast<double>(removed);
}
BENCHMARK(BM_InsertFrame)->Arg(1)->Arg(2)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);

/// Cropping one frame's shell: a 40 m radius so that 0.72 m of motion really drops points (the
/// scans rarely reach 100 m), including the normal updates of the new map border (thread CPU time).
void BM_CropFrame(benchmark::State& state) {
  swicp::map::VoxelMapConfig config = eagerConfig();
  config.max_radius = 40.0;
  std::size_t removed = 0;
  std::size_t size = 0;
  for (auto _ : state) {
    auto map = buildMap(kFrames - 1, config);
    map->insert(data().map_frames.back(), kFrames - 1);
    size = map->size();
    const double t0 = threadSeconds();
    removed = map->removeFarFrom(framePosition(kFrames - 1));
    state.SetIterationTime(threadSeconds() - t0);
  }
  state.counters["map_points"] = static_cast<double>(size);
  state.counters["removed"] = static_cast<double>(removed);
}
BENCHMARK(BM_CropFrame)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);

/// First frame into an empty map: every point is new and needs a normal.
void BM_InsertFirstFrame(benchmark::State& state) {
  for (auto _ : state) {
    VoxelMap map(eagerConfig());
    benchmark::DoNotOptimize(map.insert(data().map_frames.front(), 0));
  }
  state.counters["scan_points"] = static_cast<double>(data().map_frames.front().size());
}
BENCHMARK(BM_InsertFirstFrame)->Unit(benchmark::kMillisecond);

/// Normals of the whole KITTI-size map from scratch (what a full recompute per frame would cost).
void BM_AllNormalsFromScratch(benchmark::State& state) {
  Scan all;
  for (const auto& m : fullMap().points()) all.push_back(ScanPoint(m.x, m.y, m.z));
  for (auto _ : state) {
    VoxelMap map(eagerConfig());
    benchmark::DoNotOptimize(map.insert(all, 0));
  }
  describe(state);
}
BENCHMARK(BM_AllNormalsFromScratch)->Unit(benchmark::kMillisecond);

// ---- nearest-neighbour structures: build -----------------------------------------------------------

void BM_KdTreeBuild_PclFlann(benchmark::State& state) {
  const auto cloud = std::make_shared<const VoxelMap::Cloud>(fullMap().points());
  for (auto _ : state) {
    pcl::KdTreeFLANN<MapPoint> tree;
    tree.setInputCloud(cloud);
    benchmark::ClobberMemory();
  }
  describe(state);
}
BENCHMARK(BM_KdTreeBuild_PclFlann)->Unit(benchmark::kMillisecond);

std::vector<float> flatPoints(const VoxelMap::Cloud& cloud, std::size_t begin, std::size_t end) {
  std::vector<float> xyz;
  xyz.reserve(3 * (end - begin));
  for (std::size_t i = begin; i < end; ++i) xyz.insert(xyz.end(), {cloud[i].x, cloud[i].y, cloud[i].z});
  return xyz;
}

/// FLANN's randomised kd-tree (1 tree) grown by addPoints with one frame's worth of new points.
void BM_KdTreeAddPoints_FlannIncremental(benchmark::State& state) {
  const auto& cloud = fullMap().points();
  const std::size_t added = data().map_frames.back().size() / 2;  // about what a steady frame adds
  const std::size_t base = cloud.size() - added;
  std::vector<float> base_xyz = flatPoints(cloud, 0, base);
  std::vector<float> new_xyz = flatPoints(cloud, base, cloud.size());
  for (auto _ : state) {
    state.PauseTiming();
    flann::Index<flann::L2_Simple<float>> index(flann::Matrix<float>(base_xyz.data(), base, 3),
                                                flann::KDTreeIndexParams(1));
    index.buildIndex();
    state.ResumeTiming();
    index.addPoints(flann::Matrix<float>(new_xyz.data(), added, 3), 2.0F);
    benchmark::ClobberMemory();
  }
  state.counters["added"] = static_cast<double>(added);
  describe(state);
}
BENCHMARK(BM_KdTreeAddPoints_FlannIncremental)->Unit(benchmark::kMillisecond);

// ---- nearest-neighbour structures: queries ---------------------------------------------------------

void setQueryCounters(benchmark::State& state, std::size_t found) {
  describe(state);
  state.counters["queries"] = static_cast<double>(data().queries.size());
  state.counters["found"] = static_cast<double>(found);
  state.counters["ns_per_query"] =
      benchmark::Counter(static_cast<double>(data().queries.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// max_dist in decimetres as the argument: 10 = 1 m (a converged adaptive threshold), 30 = 3 m (start-up).
void BM_Query_VoxelHash(benchmark::State& state) {
  const VoxelMap& map = fullMap();
  const float max_dist = static_cast<float>(state.range(0)) / 10.0F;
  std::size_t found = 0;
  for (auto _ : state) {
    found = 0;
    for (const auto& q : data().queries) {
      float sq = 0.0F;
      found += map.nearest(q, max_dist, &sq) >= 0 ? 1 : 0;
    }
    benchmark::DoNotOptimize(found);
  }
  setQueryCounters(state, found);
}
BENCHMARK(BM_Query_VoxelHash)->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond);

void BM_Query_PclKdTreeFlann(benchmark::State& state) {
  pcl::KdTreeFLANN<MapPoint> tree;
  tree.setInputCloud(std::make_shared<const VoxelMap::Cloud>(fullMap().points()));
  const float max_sq = std::pow(static_cast<float>(state.range(0)) / 10.0F, 2.0F);
  std::vector<int> idx(1);
  std::vector<float> d(1);
  std::size_t found = 0;
  for (auto _ : state) {
    found = 0;
    for (const auto& q : data().queries) {
      MapPoint p;
      p.getVector3fMap() = q;
      if (tree.nearestKSearch(p, 1, idx, d) == 1 && d[0] <= max_sq) ++found;
    }
    benchmark::DoNotOptimize(found);
  }
  setQueryCounters(state, found);
}
BENCHMARK(BM_Query_PclKdTreeFlann)->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond);

/// Exact search (unlimited checks) in the randomised tree after an incremental addPoints.
void BM_Query_FlannIncremental(benchmark::State& state) {
  const auto& cloud = fullMap().points();
  const std::size_t added = data().map_frames.back().size() / 2;
  const std::size_t base = cloud.size() - added;
  std::vector<float> base_xyz = flatPoints(cloud, 0, base);
  std::vector<float> new_xyz = flatPoints(cloud, base, cloud.size());
  flann::Index<flann::L2_Simple<float>> index(flann::Matrix<float>(base_xyz.data(), base, 3),
                                              flann::KDTreeIndexParams(1));
  index.buildIndex();
  index.addPoints(flann::Matrix<float>(new_xyz.data(), added, 3), 2.0F);
  const float max_sq = std::pow(static_cast<float>(state.range(0)) / 10.0F, 2.0F);
  flann::SearchParams params(flann::FLANN_CHECKS_UNLIMITED);
  std::size_t idx = 0;
  float dist = 0.0F;
  std::size_t found = 0;
  for (auto _ : state) {
    found = 0;
    for (const auto& q : data().queries) {
      float qv[3] = {q.x(), q.y(), q.z()};
      flann::Matrix<float> query(qv, 1, 3);
      flann::Matrix<std::size_t> indices(&idx, 1, 1);
      flann::Matrix<float> dists(&dist, 1, 1);
      index.knnSearch(query, indices, dists, 1, params);
      if (dist <= max_sq) ++found;
    }
    benchmark::DoNotOptimize(found);
  }
  setQueryCounters(state, found);
}
BENCHMARK(BM_Query_FlannIncremental)->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond);

/// Same voxel-hash queries split over two threads (the registration queries in parallel).
void BM_Query_VoxelHash_2Threads(benchmark::State& state) {
  const VoxelMap& map = fullMap();
  const auto& queries = data().queries;
  std::size_t found = 0;
  for (auto _ : state) {
    std::size_t counts[2] = {0, 0};
    auto work = [&](std::size_t t) {
      for (std::size_t i = t; i < queries.size(); i += 2)
        counts[t] += map.nearest(queries[i], 1.0F, nullptr) >= 0 ? 1 : 0;
    };
    std::thread other(work, 1);
    work(0);
    other.join();
    found = counts[0] + counts[1];
    benchmark::DoNotOptimize(found);
  }
  setQueryCounters(state, found);
}
BENCHMARK(BM_Query_VoxelHash_2Threads)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
