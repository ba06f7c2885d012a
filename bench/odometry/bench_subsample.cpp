// Scan subsampling (the map subset's first point per voxel, after the range crop) on KITTI HDL-64E
// geometry: swicp's cropAndDownsample against a plain baseline in the same binary, a
// std::unordered_set of std::floor keys, so the ratio holds on any machine. On the six real scans of
// ../shared/data; without them both benchmarks report the missing folder and skip.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <tuple>
#include <unordered_set>
#include <vector>

#include "swicp/io/sequence.hpp"
#include "swicp/odometry/preprocess.hpp"

namespace {

using swicp::ScanPoint;
using swicp::odometry::Cloud;

constexpr double kVoxel = 0.8;  // the car sizes' map voxel (docs/config.md)
constexpr double kMinRange = 2.0;
constexpr double kMaxRange = 100.0;

/// The six real scans, or none without ../shared/data.
const std::vector<Cloud>& scans() {
  static const std::vector<Cloud> s = [] {
    std::vector<Cloud> out;
    const std::filesystem::path kitti =
        std::filesystem::path(SWICP_SHARED_DATA_DIR) / "kitti_hdl64_6frames/sequences/00";
    if (std::filesystem::exists(kitti)) {
      const auto sequence = swicp::io::Sequence::open(kitti);
      for (std::size_t i = 0; i < sequence.size(); ++i) out.push_back(sequence.readScan(i));
    }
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
  if (scans().empty()) {
    state.SkipWithError("needs ../shared/data/kitti_hdl64_6frames");
    return;
  }
  std::size_t kept = 0;
  std::size_t returns = 0;
  for (auto _ : state) {
    kept = 0;
    returns = 0;
    for (const Cloud& scan : scans()) {
      kept += subsample(scan).size();
      returns += scan.size();
    }
  }
  state.counters["scans"] = static_cast<double>(scans().size());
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
