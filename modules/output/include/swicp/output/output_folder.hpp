#pragma once
// swicp_odometry's output folder: poses.txt (KITTI, ground-truth frame), poses_lidar.txt,
// poses_tum.txt and frames.csv, each appended and flushed per frame so an interrupted run leaves
// parseable files; at the end optionally map.pcd and, with ground truth, metrics.json and
// trajectory.svg.
#include <filesystem>
#include <optional>

#include "swicp/io/poses.hpp"
#include "swicp/odometry/runner.hpp"
#include "swicp/output/frames_csv.hpp"

namespace swicp::output {

class OutputFolder : public odometry::RunObserver {
 public:
  /// `save_map`: write map.pcd even when the config's odometry.save_map is false.
  explicit OutputFolder(std::filesystem::path folder, bool save_map = false);

  [[nodiscard]] const std::filesystem::path& folder() const { return folder_; }
  /// The metrics as metrics.json holds them (est_file: this folder's poses.txt); empty before finished().
  [[nodiscard]] const std::optional<eval::EvaluationReport>& metrics() const { return metrics_; }

  /// Creates the folder (an Error naming it when that fails) and truncates every per-frame file.
  void started(const odometry::RunStart& start) override;
  void frameDone(const odometry::FrameDone& frame) override;
  void finished(const odometry::RunSummary& summary, const odometry::RunEnd& end) override;

 private:
  std::filesystem::path folder_;
  bool save_map_;
  io::KittiPoseWriter poses_;
  io::KittiPoseWriter poses_lidar_;
  io::TumPoseWriter poses_tum_;
  FramesCsvWriter frames_;
  std::optional<eval::EvaluationReport> metrics_;
};

/// runSequence() with an OutputFolder at `folder` first, then `also` (a console report, say).
odometry::RunSummary runToFolder(const odometry::RunOptions& options, const std::filesystem::path& folder,
                                 bool save_map = false, const std::vector<odometry::RunObserver*>& also = {});

}  // namespace swicp::output
