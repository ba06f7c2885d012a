#pragma once
// Runs the odometry pipeline over a sequence folder: poses in the ground truth's frame, a summary and,
// with ground truth, the metrics. It writes no file and prints nothing; what happens with each frame is
// up to the RunObservers the caller passes: swicp/output/output_folder.hpp writes swicp_odometry's
// files, the CLI adds its console report, the tests need neither.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "swicp/eval/report.hpp"
#include "swicp/io/poses.hpp"
#include "swicp/io/sequence.hpp"
#include "swicp/map/voxel_map.hpp"
#include "swicp/odometry/config.hpp"
#include "swicp/odometry/frame_result.hpp"
#include "swicp/odometry/scan_scale.hpp"

namespace swicp::odometry {

struct RunOptions {
  std::filesystem::path sequence;
  std::optional<std::filesystem::path> config;  // default: configs/<ontology>/default.ini
  std::size_t start = 0;
  std::optional<std::size_t> end;  // exclusive; default: the sequence's size
  unsigned threads = 1;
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

/// What a run is about to process: told once, after the config is read and before the first frame.
struct RunStart {
  const io::Sequence& sequence;
  const OdometryConfig& config;
  const std::filesystem::path& config_file;
  std::size_t start;  // frames [start, end)
  std::size_t end;
  std::vector<std::string> state_names;  // the weight stages' state columns ("<stage>.<name>"), fixed per run
};

/// One processed frame.
struct FrameDone {
  std::size_t index;  // in the sequence
  std::size_t done;   // frames processed so far, this one included
  std::size_t total;
  const FrameResult& result;
  const Eigen::Isometry3d& pose_gt;  // result.pose in the ground truth's frame
  double time;                       // s: times.txt, else index × odometry.scan_period
  double elapsed_s;                  // wall time since the first frame started
};

/// What the run leaves besides its summary.
struct RunEnd {
  const io::Sequence& sequence;
  const io::Trajectory* ground_truth;  // frames [start, end) of it; null without ground truth
  const map::VoxelMap& map;            // the final local map
};

/// Told about a run as it goes. Each hook may throw (a full disk): the run stops with that error, and
/// whatever an observer wrote before stays valid.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void started(const RunStart& /*start*/) {}
  /// The sizes `auto` chose, once the first usable scan has set them.
  virtual void scaleChosen(const ScanScale& /*scale*/) {}
  virtual void frameDone(const FrameDone& /*frame*/) {}
  virtual void finished(const RunSummary& /*summary*/, const RunEnd& /*end*/) {}
};

/// Processes frames [start, end), telling every observer (in order) about each step. Bad input throws
/// swicp::Error naming the file.
RunSummary runSequence(const RunOptions& options, const std::vector<RunObserver*>& observers = {});

}  // namespace swicp::odometry
