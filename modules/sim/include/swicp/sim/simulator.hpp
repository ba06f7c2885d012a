#pragma once
// Writes a simulated sequence folder that swicp::io::Sequence reads unchanged:
//   velodyne/NNNNNN.bin, labels/NNNNNN.label   (urban, urban-dynamic, highway: SemanticKITTI layout)
//   os1_cloud_node_kitti_bin/, os1_cloud_node_semantickitti_label_id/   (offroad: RELLIS-3D layout)
//   probs/NNNNNN.bin (float32 per point), point_times/NNNNNN.bin (float32 s since sweep start; --skew),
//   poses.txt (ground truth, camera frame: Tr · T_lidar · Tr⁻¹, first pose identity), calib.txt (Tr),
//   times.txt (frame k at k / rate s).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "swicp/sim/label_noise.hpp"
#include "swicp/sim/platform.hpp"
#include "swicp/sim/scanner.hpp"
#include "swicp/sim/scene.hpp"

namespace swicp::sim {

struct SimOptions {
  std::string scenario = "urban";
  std::size_t frames = 100;
  std::uint64_t seed = 1;
  std::string sensor;  // empty: defaultSensor(scenario)
  bool predicted_labels = true;
  bool skew = false;
  /// With skew: write point_times/. Off imitates RELLIS-3D's and KITTI's released scan files, which are
  /// motion-distorted but carry no per-point times, so the odometry cannot deskew them.
  bool point_times = true;
  bool ideal_sensor = false;         // no calibration error, no mixed pixels (sensor::makeIdeal)
  std::filesystem::path trajectory;  // KITTI camera-frame poses to follow (empty: plan a drive)
  std::filesystem::path confusion;   // empty: configs/sim/confusion_<ontology>.ini
  std::filesystem::path render;      // picture of frame render_frame (.png or .svg)
  std::size_t render_frame = 0;
  Platform platform = Platform::car;  // what carries the sensor (platform.hpp)
  /// Frames per second, in (0, 100]. Each frame is one full sweep of the sensor (its rotation period,
  /// 0.1 s for all models) starting at k / rate: at 2 Hz the frames are keyframes of a 10 Hz sensor.
  double rate = 10.0;
};

/// KITTI 00's velodyne->camera Tr, used as the calibration of every simulated sequence.
Eigen::Isometry3d defaultTr();

struct SimSummary {
  std::size_t frames = 0;
  std::size_t points = 0;
  double path_length = 0.0;                          // m, ground truth
  std::map<std::uint32_t, std::uint64_t> gt_counts;  // semantic id -> points (ground truth)
  std::uint64_t labelled = 0;                        // returned points
  std::uint64_t mislabelled = 0;                     // predicted != ground truth
};

/// The simulator one frame at a time (tests and benchmarks use this; the app uses simulateSequence).
class Simulator {
 public:
  explicit Simulator(const SimOptions& options);
  [[nodiscard]] const Scene& scene() const { return *scene_; }
  [[nodiscard]] std::size_t frames() const { return scene_->frames; }
  /// Sensor pose of frame k in the world (LiDAR frame, z up).
  [[nodiscard]] Eigen::Isometry3d lidarPose(std::size_t frame) const;
  /// Ground-truth scan (labels = ground truth, probability 1).
  [[nodiscard]] SimulatedScan groundTruthScan(std::size_t frame) const;
  /// The scan as written: ground truth or predicted labels per the options.
  [[nodiscard]] SimulatedScan scan(std::size_t frame) const;
  [[nodiscard]] const ConfusionModel* confusion() const { return confusion_ ? &*confusion_ : nullptr; }

 private:
  SimOptions options_;
  std::unique_ptr<Scene> scene_;
  std::optional<ConfusionModel> confusion_;
};

/// Generates and writes the whole folder; `progress(k)` after each frame. Throws swicp::Error.
SimSummary simulateSequence(const SimOptions& options, const std::filesystem::path& out,
                            const std::function<void(std::size_t)>& progress = {});

}  // namespace swicp::sim
