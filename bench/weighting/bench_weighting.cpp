// Weight pipeline cost per correspondence batch and its share of an ICP iteration.
//   BM_Pipeline/<n>        default.ini's 4 stages (stability, robust_kernel adaptive, C_sem, lambda) on n
//   BM_IcpIteration/<n>    one SemanticICP iteration (search + solve, uniform weights) with n points
//   BM_OverheadRatio/<n>   both measured in the same loop (thread CPU time); overhead_pct = pipeline / iteration
#include <benchmark/benchmark.h>

#include <time.h>

#include <random>

#include "swicp/registration/semantic_icp.hpp"
#include "swicp/weighting/weight_pipeline.hpp"

namespace {

using MapCloud = pcl::PointCloud<swicp::MapPoint>;
using ScanCloud = pcl::PointCloud<swicp::ScanPoint>;

const std::uint32_t kLabels[] = {40, 48, 50, 51, 70, 72, 10, 252, 80, 0};

struct Batch {
  std::vector<float> source_xyz, target_xyz, normal, source_p, target_p, residual, sq;
  std::vector<std::uint32_t> source_label, target_label, observations;
  explicit Batch(std::size_t n) {
    std::mt19937 rng(3);
    std::normal_distribution<float> noise(0.0F, 0.05F);
    std::uniform_int_distribution<std::size_t> label(0, std::size(kLabels) - 1);
    std::uniform_int_distribution<std::uint32_t> seen(1, 20);
    for (std::size_t i = 0; i < n; ++i) {
      const float r = noise(rng);
      source_xyz.insert(source_xyz.end(), {static_cast<float>(i) * 0.01F, 1.0F, r});
      target_xyz.insert(target_xyz.end(), {static_cast<float>(i) * 0.01F, 1.0F, 0.0F});
      normal.insert(normal.end(), {0.0F, 0.0F, 1.0F});
      residual.push_back(r);
      sq.push_back(r * r);
      source_label.push_back(kLabels[label(rng)]);
      target_label.push_back(i % 7 == 0 ? kLabels[label(rng)] : source_label.back());
      source_p.push_back(0.6F + 0.4F * static_cast<float>(i % 10) / 10.0F);
      target_p.push_back(0.8F);
      observations.push_back(seen(rng));
    }
  }
  [[nodiscard]] swicp_weight_batch view() const {
    swicp_weight_batch b{};
    b.struct_size = sizeof(b);
    b.count = residual.size();
    b.source_xyz = source_xyz.data();
    b.target_xyz = target_xyz.data();
    b.target_normal = normal.data();
    b.source_label = source_label.data();
    b.source_probability = source_p.data();
    b.target_label = target_label.data();
    b.target_probability = target_p.data();
    b.residual = residual.data();
    b.squared_distance = sq.data();
    b.target_observations = observations.data();
    return b;
  }
};

swicp::WeightPipeline defaultPipeline() {
  const auto config = swicp::IniDocument::load(std::string(SWICP_SOURCE_DIR) + "/configs/semantickitti/default.ini");
  return swicp::WeightPipeline::fromConfig(config, swicp::LabelMap::builtin("semantickitti"));
}

/// A street-like target (ground and two façades with exact normals) and a scan of n points of it.
struct Scene {
  MapCloud::Ptr map = std::make_shared<MapCloud>();
  ScanCloud::Ptr scan = std::make_shared<ScanCloud>();
  explicit Scene(std::size_t n) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-30.0F, 30.0F), h(0.0F, 8.0F);
    const auto add = [&](float x, float y, float z, float nx, float ny, float nz, std::uint32_t label) {
      swicp::MapPoint m;
      m.x = x, m.y = y, m.z = z, m.normal_x = nx, m.normal_y = ny, m.normal_z = nz;
      m.label = label, m.observations = 10, m.planarity = 1.0F;
      map->push_back(m);
    };
    for (std::size_t i = 0; i < 3 * n; ++i) {
      switch (i % 3) {
        case 0:
          add(u(rng), u(rng) / 4, 0.0F, 0, 0, 1, 40);
          break;
        case 1:
          add(u(rng), -8.0F, h(rng), 0, 1, 0, 50);
          break;
        default:
          add(u(rng) / 2 + 15, 8.0F + 0.2F * u(rng) / 30, h(rng), 0.0F, -1.0F, 0.0F, 50);
          break;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      const auto& m = (*map)[(i * 2654435761U) % map->size()];
      scan->push_back(swicp::ScanPoint(m.x + 0.1F, m.y - 0.05F, m.z + 0.02F, 0, m.label, 0.9F));
    }
  }
};

void runIteration(const Scene& scene) {
  swicp::SemanticICP<> icp;
  icp.setInputSource(scene.scan);
  icp.setInputTarget(scene.map);
  icp.setMaxCorrespondenceDistance(1.0);
  icp.setMaximumIterations(1);
  icp.setNumberOfThreads(1);
  ScanCloud out;
  icp.align(out, Eigen::Matrix4f::Identity());
  benchmark::DoNotOptimize(icp.getFinalTransformation());
}

void BM_Pipeline(benchmark::State& state) {
  const Batch batch(static_cast<std::size_t>(state.range(0)));
  auto pipeline = defaultPipeline();
  std::vector<float> w(batch.residual.size());
  std::string error;
  const auto view = batch.view();
  for (auto _ : state) {
    pipeline.compute(view, w.data(), error);
    benchmark::DoNotOptimize(w.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Pipeline)->Arg(20000)->Unit(benchmark::kMicrosecond);

// Includes the target KD-tree build, which a VoxelMap target amortises over a whole frame; so the
// per-iteration share of the pipeline is reported by BM_OverheadRatio against the search-only case too.
void BM_IcpIteration(benchmark::State& state) {
  const Scene scene(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) runIteration(scene);
}
BENCHMARK(BM_IcpIteration)->Arg(20000)->Unit(benchmark::kMillisecond);

/// This thread's CPU time: on a shared, loaded machine wall time would charge other processes' work
/// (preemptions) to whichever of the two measured parts happened to be running.
double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void BM_OverheadRatio(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Batch batch(n);
  const Scene scene(n);
  auto pipeline = defaultPipeline();
  std::vector<float> w(n);
  std::string error;
  const auto view = batch.view();
  // An ICP on a fixed target: search + solve per iteration, KD-tree built once outside the loop.
  swicp::SemanticICP<> icp;
  icp.setInputSource(scene.scan);
  icp.setInputTarget(scene.map);
  icp.setMaxCorrespondenceDistance(1.0);
  icp.setNumberOfThreads(1);
  icp.setConvergenceTolerances(0.0, 0.0);
  constexpr int kIterations = 5;
  icp.setMaximumIterations(kIterations);
  double pipeline_s = 0, icp_s = 0;
  for (auto _ : state) {
    const double t0 = threadCpuSeconds();
    pipeline.compute(view, w.data(), error);
    const double t1 = threadCpuSeconds();
    ScanCloud out;
    icp.align(out, Eigen::Matrix4f::Identity());
    const double t2 = threadCpuSeconds();
    pipeline_s += t1 - t0;
    icp_s += (t2 - t1) / std::max(1, icp.report().iterations);
  }
  state.counters["overhead_pct"] = 100.0 * pipeline_s / icp_s;
  state.counters["pipeline_us"] = 1e6 * pipeline_s / static_cast<double>(state.iterations());
  state.counters["icp_iteration_us"] = 1e6 * icp_s / static_cast<double>(state.iterations());
}
BENCHMARK(BM_OverheadRatio)->Arg(20000)->Unit(benchmark::kMillisecond);

}  // namespace

namespace {
// One stage at a time (plugin defaults), to see where the pipeline's time goes.
void BM_Stage(benchmark::State& state, const std::string& stage_config) {
  const Batch batch(20000);
  auto pipeline = swicp::WeightPipeline::fromConfig(swicp::IniDocument::parse(stage_config, "bench.ini"),
                                                    swicp::LabelMap::builtin("semantickitti"));
  std::vector<float> w(batch.residual.size());
  std::string error;
  const auto view = batch.view();
  for (auto _ : state) {
    pipeline.compute(view, w.data(), error);
    benchmark::DoNotOptimize(w.data());
  }
}
BENCHMARK_CAPTURE(BM_Stage, none, std::string("[dataset]\n"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, stability, std::string("[pipeline]\nstages = stability\n"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, huber_fixed, std::string("[pipeline]\nstages = robust_kernel\n"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, huber_adaptive,
                  std::string("[pipeline]\nstages = robust_kernel\n[stage.robust_kernel]\nadaptive = true\n"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, semantic_compatibility, std::string("[pipeline]\nstages = semantic_compatibility\n"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, class_weight, std::string("[pipeline]\nstages = class_weight\n"))
    ->Unit(benchmark::kMicrosecond);
}  // namespace

BENCHMARK_MAIN();
