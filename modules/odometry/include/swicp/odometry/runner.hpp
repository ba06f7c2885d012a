#pragma once
// Runs the odometry pipeline over a sequence folder and writes every output file of swicp_odometry.
// The CLI is a thin shell around runSequence(); tests call it directly.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "swicp/eval/report.hpp"
#include "swicp/io/poses.hpp"
#include "swicp/odometry/frame_result.hpp"

namespace swicp::odometry {

struct RunOptions {
  std::filesystem::path sequence;
  std::optional<std::filesystem::path> config;  // default: configs/<ontology>/default.ini
  std::filesystem::path output;
  std::size_t start = 0;
  std::optional<std::size_t> end;  // exclusive; default: the sequence's size
  unsigned threads = 1;
  bool quiet = false;
  bool save_map = false;                           // or odometry.save_map in the config
  bool progress = false;                           // a progress line on stderr (the CLI sets it on a TTY)
  std::vector<std::string> overrides;              // "section.key=value", applied after the file
  std::vector<std::filesystem::path> plugin_dirs;  // extra weight-plugin directories
};

struct RunSummary {
  std::filesystem::path config_file;
  std::size_t frames = 0;
  std::size_t fallbacks = 0;
  std::size_t degenerate = 0;
  double median_ms = 0.0;
  double p95_ms = 0.0;
  io::Trajectory poses;  // in the ground truth's frame (camera frame when calib.txt has Tr)
  io::Trajectory poses_lidar;
  std::vector<FrameResult> frame_results;         // what frames.csv holds, one per frame
  std::optional<eval::EvaluationReport> metrics;  // when the sequence has ground truth
};

/// The sequence's ground-truth frame: camera when calib.txt has Tr, else the LiDAR frame itself. Public
/// so that other drivers of OdometryPipeline (the Python bindings) convert exactly as the runner does.
struct FrameConvention {
  std::optional<Eigen::Isometry3d> tr;
  [[nodiscard]] Eigen::Isometry3d toGt(const Eigen::Isometry3d& lidar) const {
    return tr ? Eigen::Isometry3d(*tr * lidar * tr->inverse()) : lidar;
  }
  [[nodiscard]] Eigen::Isometry3d toLidar(const Eigen::Isometry3d& gt) const {
    return tr ? Eigen::Isometry3d(tr->inverse() * gt * *tr) : gt;
  }
};

/// The config file the runner uses for a sequence when --config is omitted.
std::filesystem::path defaultConfigFor(const std::string& ontology);

/// Processes frames [start, end) and writes into options.output: poses.txt, poses_lidar.txt,
/// poses_tum.txt, frames.csv (all appended and flushed per frame), optionally map.pcd and, with ground
/// truth, metrics.json and trajectory.svg. Bad input throws swicp::Error naming the file; whatever was
/// written before stays valid.
RunSummary runSequence(const RunOptions& options);

}  // namespace swicp::odometry
