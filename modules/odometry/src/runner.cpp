#include "swicp/odometry/runner.hpp"

#include <algorithm>
#include <chrono>

#include "swicp/core/error.hpp"
#include "swicp/core/label_map.hpp"
#include "swicp/core/paths.hpp"
#include "swicp/odometry/pipeline.hpp"

namespace swicp::odometry {

namespace {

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

}  // namespace

std::filesystem::path defaultConfigFor(const std::string& ontology) {
  return findConfigFile(std::filesystem::path(ontology) / "default.ini");
}

RunSummary runSequence(const RunOptions& options, const std::vector<RunObserver*>& observers) {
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
  RunStart start{sequence, config, summary.config_file, options.start, end, {}};
  for (const auto& [name, value] : weights.stateReport()) start.state_names.push_back(name);
  for (RunObserver* o : observers) o->started(start);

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
    if (!had_scale && pipeline.scanScale()) {
      for (RunObserver* o : observers) o->scaleChosen(*pipeline.scanScale());
    }
    const Eigen::Isometry3d in_gt_frame = convention.toGt(result.pose);
    summary.poses.push_back(in_gt_frame);
    summary.poses_lidar.push_back(result.pose);
    summary.frame_results.push_back(result);
    summary.fallbacks += result.fallback ? 1 : 0;
    summary.degenerate += result.degenerate ? 1 : 0;
    runtimes.push_back(result.runtime_ms);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const FrameDone done{i, i - options.start + 1, end - options.start, result, in_gt_frame, timeOf(i), elapsed};
    for (RunObserver* o : observers) o->frameDone(done);
  }
  summary.frames = end - options.start;
  summary.median_ms = percentile(runtimes, 0.5);
  summary.p95_ms = percentile(runtimes, 0.95);

  std::optional<io::Trajectory> gt_range;
  if (gt) {
    gt_range.emplace(gt->begin() + static_cast<std::ptrdiff_t>(options.start),
                     gt->begin() + static_cast<std::ptrdiff_t>(end));
    summary.metrics = eval::evaluate(*gt_range, summary.poses);
    summary.metrics->gt_file = (sequence.directory() / "poses.txt").string();
  }
  const RunEnd finished{sequence, gt_range ? &*gt_range : nullptr, pipeline.localMap()};
  for (RunObserver* o : observers) o->finished(summary, finished);
  return summary;
}

}  // namespace swicp::odometry
