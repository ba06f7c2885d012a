#include "swicp/odometry/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "swicp/core/error.hpp"
#include "swicp/core/label_map.hpp"
#include "swicp/core/paths.hpp"
#include "swicp/eval/svg_plot.hpp"
#include "swicp/io/sequence.hpp"
#include "swicp/odometry/map_export.hpp"
#include "swicp/odometry/pipeline.hpp"

namespace swicp::odometry {

namespace {

/// Everything written per frame, opened (and truncated) before the first frame.
struct Writers {
  io::KittiPoseWriter poses;
  io::KittiPoseWriter poses_lidar;
  io::TumPoseWriter poses_tum;
  FramesCsvWriter frames;

  Writers(const std::filesystem::path& out, std::vector<std::string> state_names) {
    poses.open(out / "poses.txt");
    poses_lidar.open(out / "poses_lidar.txt");
    poses_tum.open(out / "poses_tum.txt");
    frames.open(out / "frames.csv", std::move(state_names));
  }
};

IniDocument loadConfig(const RunOptions& options, const io::Sequence& sequence, std::filesystem::path& used) {
  used = options.config ? *options.config : defaultConfigFor(sequence.ontology());
  std::error_code ec;
  if (!std::filesystem::is_regular_file(used, ec)) fail(used, "config file not found");
  IniDocument doc = IniDocument::load(used);
  for (const auto& assignment : options.overrides) applyOverride(doc, assignment);
  return doc;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto index = static_cast<std::size_t>(
      std::clamp(q * static_cast<double>(values.size() - 1) + 0.5, 0.0, static_cast<double>(values.size() - 1)));
  return values[index];
}

void printProgress(std::size_t done, std::size_t total, std::size_t frame, double elapsed_s) {
  const double hz = elapsed_s > 0.0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const double eta = hz > 0.0 ? static_cast<double>(total - done) / hz : 0.0;
  std::fprintf(stderr, "\rframe %zu (%zu/%zu)  %.1f Hz  ETA %.0f s   ", frame, done, total, hz, eta);
  std::fflush(stderr);
}

/// Says once which sizes `auto` chose: a user whose scans are unlike the defaults' must see why.
void printScale(const ScanScale& scale, bool progress) {
  std::fprintf(stderr,
               "%ssizes: map voxel %.3g m, registration voxel %.3g m, initial threshold %.3g m "
               "(first scan: 90th-percentile range %.1f m, %zu registration points)\n",
               progress ? "\n" : "", scale.map_voxel, scale.registration_voxel, scale.initial_threshold,
               scale.range_p90, scale.registration_points);
}

void writeEvaluation(const RunOptions& options, const io::Sequence& sequence, std::size_t start, std::size_t end,
                     RunSummary& summary) {
  const auto& gt_all = *sequence.groundTruth();
  const io::Trajectory gt(gt_all.begin() + static_cast<std::ptrdiff_t>(start),
                          gt_all.begin() + static_cast<std::ptrdiff_t>(end));
  summary.metrics = eval::evaluate(gt, summary.poses);
  summary.metrics->gt_file = (sequence.directory() / "poses.txt").string();
  summary.metrics->est_file = (options.output / "poses.txt").string();
  eval::writeJson(options.output / "metrics.json", *summary.metrics);
  eval::SvgOptions svg;
  svg.title = "swicp_odometry: " + sequence.directory().filename().string() + " (top view)";
  eval::writeTrajectorySvg(options.output / "trajectory.svg", gt, summary.poses, svg);
  if (!options.quiet) std::cout << eval::formatTable(*summary.metrics) << std::flush;
}

}  // namespace

std::filesystem::path defaultConfigFor(const std::string& ontology) {
  return findConfigFile(std::filesystem::path(ontology) / "default.ini");
}

RunSummary runSequence(const RunOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(options.sequence, ec)) fail(options.sequence, "sequence folder not found");
  io::Sequence sequence = io::Sequence::open(options.sequence);
  RunSummary summary;
  IniDocument doc = loadConfig(options, sequence, summary.config_file);
  const OdometryConfig config = parseConfig(doc);
  if (const auto ontology = doc.get("dataset", "ontology"); ontology && *ontology != sequence.ontology()) {
    sequence = io::Sequence::open(options.sequence, io::SequenceOptions{*ontology});
  }
  const LabelMap labels = LabelMap::builtin(sequence.ontology());
  WeightPipeline weights = WeightPipeline::fromConfig(doc, labels, options.plugin_dirs);

  const std::size_t end = std::min(options.end.value_or(sequence.size()), sequence.size());
  if (options.start >= end) {
    fail(options.sequence, "empty frame range [" + std::to_string(options.start) + ", " + std::to_string(end) +
                               ") for a sequence of " + std::to_string(sequence.size()) + " frames");
  }
  std::filesystem::create_directories(options.output, ec);
  if (!std::filesystem::is_directory(options.output)) fail(options.output, "cannot create output folder");
  std::vector<std::string> state_names;  // the stages report the same names every frame
  for (const auto& [name, value] : weights.stateReport()) state_names.push_back(name);
  Writers writers(options.output, std::move(state_names));

  const FrameConvention convention{sequence.calibTr()};
  OdometryPipeline pipeline(config, std::move(weights), options.threads);
  pipeline.setOntology(labels);
  const auto& gt = sequence.groundTruth();
  if (gt) pipeline.setInitialPose(convention.toLidar((*gt)[options.start]));
  const auto& times = sequence.times();
  const auto timeOf = [&](std::size_t i) {
    return times.size() == sequence.size() ? times[i] : static_cast<double>(i) * config.odometry.scan_period;
  };

  std::vector<double> runtimes;
  const auto started = std::chrono::steady_clock::now();
  for (std::size_t i = options.start; i < end; ++i) {
    if (i > options.start && times.size() == sequence.size()) pipeline.setFramePeriod(times[i] - times[i - 1]);
    const bool had_scale = pipeline.scanScale().has_value();
    const FrameResult result = pipeline.process(sequence.readScan(i), i);
    if (!had_scale && pipeline.scanScale() && !options.quiet) printScale(*pipeline.scanScale(), options.progress);
    const Eigen::Isometry3d in_gt_frame = convention.toGt(result.pose);
    writers.poses.append(in_gt_frame);
    writers.poses_lidar.append(result.pose);
    writers.poses_tum.append(in_gt_frame, timeOf(i));
    writers.frames.append(result);
    summary.poses.push_back(in_gt_frame);
    summary.poses_lidar.push_back(result.pose);
    summary.frame_results.push_back(result);
    summary.fallbacks += result.fallback ? 1 : 0;
    summary.degenerate += result.degenerate ? 1 : 0;
    runtimes.push_back(result.runtime_ms);
    if (result.fallback && !options.quiet) {
      std::fprintf(stderr, "%sframe %zu: fallback to the prediction (%s)%s%s\n", options.progress ? "\n" : "", i,
                   std::string(fallbackReasonName(result.reason)).c_str(), result.detail.empty() ? "" : ": ",
                   result.detail.c_str());
    }
    if (options.progress && !options.quiet) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      printProgress(i - options.start + 1, end - options.start, i, elapsed);
    }
  }
  if (options.progress && !options.quiet) std::fprintf(stderr, "\n");
  summary.frames = end - options.start;
  summary.median_ms = percentile(runtimes, 0.5);
  summary.p95_ms = percentile(runtimes, 0.95);

  if (options.save_map || config.odometry.save_map) saveMapPcd(options.output / "map.pcd", pipeline.localMap());
  if (gt) writeEvaluation(options, sequence, options.start, end, summary);
  return summary;
}

}  // namespace swicp::odometry
