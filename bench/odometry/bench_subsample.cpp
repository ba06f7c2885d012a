// Scan subsampling (the map subset's first point per voxel, after the range crop) on KITTI HDL-64E
// geometry: swicp's cropAndDownsample against a plain baseline in the same binary, a
// std::unordered_set of std::floor keys, so the ratio holds on any machine. The six real scans are
// used when ../shared/data is there, a synthetic street otherwise (the counters say which).
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <tuple>
#include <unordered_set>

#include "swicp/odometry/preprocess.hpp"

namespace {

using swicp::ScanPoint;
using swicp::odometry::Cloud;

constexpr double kVoxel = 0.8;  // the car sizes' map voxel (docs/config.md)
constexpr double kMinRange = 2.0;
constexpr double kMaxRange = 100.0;

Cloud readBin(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  float v[4];
  Cloud scan;
  while (in.read(reinterpret_cast<char*>(v), sizeof(v))) scan.push_back(ScanPoint(v[0], v[1], v[2], v[3]));
  return scan;
}

Cloud syntheticStreet() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> along(-60.0F, 60.0F);
  Cloud scan;
  for (int i = 0; i < 40000; ++i) {
    const float x = along(rng);
    scan.push_back(ScanPoint(x, along(rng), -1.7F));
    scan.push_back(ScanPoint(x, 8.0F, 0.05F * along(rng)));
    scan.push_back(ScanPoint(x, -8.0F, 0.05F * along(rng)));
  }
  return scan;
}

struct Scans {
  std::vector<Cloud> clouds;
  bool real = false;
};

const Scans& scans() {
  static const Scans s = [] {
    Scans out;
    const std::filesystem::path dir =
        std::filesystem::path(SWICP_SHARED_DATA_DIR) / "kitti_hdl64_6frames/sequences/00/velodyne";
    for (int i = 0; i < 6; ++i) {
      const auto file = dir / ("00000" + std::to_string(i) + ".bin");
      if (std::filesystem::exists(file)) out.clouds.push_back(readBin(file));
    }
    out.real = !out.clouds.empty();
    if (!out.real) out.clouds.push_back(syntheticStreet());
    return out;
  }();
  return s;
}

struct KeyHash {
  std::size_t operator()(const std::tuple<long, long, long>& k) const {
    return std::hash<long>()(std::get<0>(k) * 73856093L ^ std::get<1>(k) * 19349663L ^ std::get<2>(k) * 83492791L);
  }
};

/// The baseline: the same subset (first return per voxel within the range band), written plainly.
Cloud plainSubsample(const Cloud& scan) {
  std::unordered_set<std::tuple<long, long, long>, KeyHash> seen;
  Cloud out;
  const double inverse = 1.0 / kVoxel;
  for (const auto& p : scan) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const double sq = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
    if (sq < kMinRange * kMinRange || sq > kMaxRange * kMaxRange) continue;
    const auto cell = [inverse](float c) { return static_cast<long>(std::floor(double(c) * inverse)); };
    if (seen.insert({cell(p.x), cell(p.y), cell(p.z)}).second) out.push_back(p);
  }
  return out;
}

template <typename Subsample>
void run(benchmark::State& state, Subsample&& subsample) {
  std::size_t kept = 0;
  std::size_t returns = 0;
  for (auto _ : state) {
    kept = 0;
    returns = 0;
    for (const Cloud& scan : scans().clouds) {
      kept += subsample(scan).size();
      returns += scan.size();
    }
  }
  state.counters["scans"] = static_cast<double>(scans().clouds.size());
  state.counters["real_kitti"] = scans().real ? 1.0 : 0.0;
  state.counters["kept"] = static_cast<double>(kept);
  state.counters["returns"] = static_cast<double>(returns);
}

void BM_Subsample_Swicp(benchmark::State& state) {
  run(state, [](const Cloud& scan) { return swicp::odometry::cropAndDownsample(scan, kMinRange, kMaxRange, kVoxel); });
}
BENCHMARK(BM_Subsample_Swicp)->Unit(benchmark::kMillisecond);

void BM_Subsample_PlainBaseline(benchmark::State& state) { run(state, plainSubsample); }
BENCHMARK(BM_Subsample_PlainBaseline)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
