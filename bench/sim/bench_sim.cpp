// Scans per second of the simulator on one core, per sensor model and scenario (scene built once).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "swicp/sim/scanner.hpp"
#include "swicp/sim/simulator.hpp"

namespace {

void scanRate(benchmark::State& state, const std::string& scenario, const std::string& sensor, bool skew) {
  swicp::sim::SimOptions options;
  options.scenario = scenario;
  options.sensor = sensor;
  options.frames = 60;
  options.seed = 7;
  options.skew = skew;
  const swicp::sim::Simulator sim(options);
  std::size_t frame = 0;
  std::size_t points = 0;
  for (auto _ : state) {
    const auto scan = sim.scan(frame);
    points += scan.cloud.size();
    benchmark::DoNotOptimize(scan.cloud.points.data());
    frame = (frame + 1) % options.frames;
  }
  state.counters["scans_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["points_per_scan"] = static_cast<double>(points) / static_cast<double>(state.iterations());
}

void sceneBuild(benchmark::State& state, const std::string& scenario, long frames) {
  for (auto _ : state) {
    swicp::sim::SimOptions options;
    options.scenario = scenario;
    options.frames = static_cast<std::size_t>(frames);
    options.predicted_labels = false;
    const swicp::sim::Simulator sim(options);
    benchmark::DoNotOptimize(&sim);
  }
}

}  // namespace

BENCHMARK_CAPTURE(scanRate, urban_hdl64, std::string("urban"), std::string("hdl64"), false)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(scanRate, urban_hdl64_skew, std::string("urban"), std::string("hdl64"), true)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(scanRate, highway_hdl64, std::string("highway"), std::string("hdl64"), false)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(scanRate, urban_vlp32, std::string("urban"), std::string("vlp32"), false)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(scanRate, offroad_os1_64, std::string("offroad"), std::string("os1-64"), false)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(scanRate, urban_os1_64, std::string("urban"), std::string("os1-64"), false)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(sceneBuild, urban_1000_frames, std::string("urban"), 1000L)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_MAIN();
