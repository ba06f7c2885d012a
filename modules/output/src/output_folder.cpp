#include "swicp/output/output_folder.hpp"

#include "swicp/core/error.hpp"
#include "swicp/eval/svg_plot.hpp"
#include "swicp/output/map_pcd.hpp"

namespace swicp::output {

OutputFolder::OutputFolder(std::filesystem::path folder, bool save_map)
    : folder_(std::move(folder)), save_map_(save_map) {}

void OutputFolder::started(const odometry::RunStart& start) {
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  if (!std::filesystem::is_directory(folder_)) fail(folder_, "cannot create output folder");
  save_map_ = save_map_ || start.config.odometry.save_map;
  poses_.open(folder_ / "poses.txt");
  poses_lidar_.open(folder_ / "poses_lidar.txt");
  poses_tum_.open(folder_ / "poses_tum.txt");
  frames_.open(folder_ / "frames.csv", start.state_names);
}

void OutputFolder::frameDone(const odometry::FrameDone& frame) {
  poses_.append(frame.pose_gt);
  poses_lidar_.append(frame.result.pose);
  poses_tum_.append(frame.pose_gt, frame.time);
  frames_.append(frame.result);
}

void OutputFolder::finished(const odometry::RunSummary& summary, const odometry::RunEnd& end) {
  if (save_map_) saveMapPcd(folder_ / "map.pcd", end.map);
  if (!summary.metrics || end.ground_truth == nullptr) return;
  metrics_ = summary.metrics;
  metrics_->est_file = (folder_ / "poses.txt").string();
  eval::writeJson(folder_ / "metrics.json", *metrics_);
  eval::SvgOptions svg;
  svg.title = "swicp_odometry: " + end.sequence.directory().filename().string() + " (top view)";
  eval::writeTrajectorySvg(folder_ / "trajectory.svg", *end.ground_truth, summary.poses, svg);
}

odometry::RunSummary runToFolder(const odometry::RunOptions& options, const std::filesystem::path& folder,
                                 bool save_map, const std::vector<odometry::RunObserver*>& also) {
  OutputFolder output(folder, save_map);
  std::vector<odometry::RunObserver*> observers{&output};
  observers.insert(observers.end(), also.begin(), also.end());
  odometry::RunSummary summary = odometry::runSequence(options, observers);
  if (output.metrics()) summary.metrics = output.metrics();  // with est_file, as metrics.json has it
  return summary;
}

}  // namespace swicp::output
