#pragma once
// The per-frame odometry pipeline (scan-to-local-map):
//   range crop -> deskew (when the scan has per-point times) -> label-preserving voxel subsets (map,
//   registration) -> constant-velocity prediction -> SemanticICP against the VoxelMap with the
//   WeightPipeline as weight function -> sanity checks -> accept, or fall back to the prediction and
//   flag -> map update -> prune beyond the map radius.
// Poses chain in double precision: T_t = T_{t-1} · ΔT (LiDAR frame). No pose that is not finite and
// rigid is ever accepted.
#include <cstddef>
#include <memory>
#include <optional>

#include <Eigen/Geometry>

#include "swicp/map/voxel_map.hpp"
#include "swicp/odometry/config.hpp"
#include "swicp/odometry/frame_result.hpp"
#include "swicp/odometry/motion.hpp"
#include "swicp/odometry/preprocess.hpp"
#include "swicp/registration/semantic_icp.hpp"
#include "swicp/weighting/weight_pipeline.hpp"

namespace swicp::odometry {

class OdometryPipeline {
 public:
  /// `weights` may be empty (uniform weights). `threads` = correspondence-search threads (results do
  /// not depend on it).
  OdometryPipeline(const OdometryConfig& config, std::optional<WeightPipeline> weights, unsigned threads = 1);
  ~OdometryPipeline();
  OdometryPipeline(const OdometryPipeline&) = delete;
  OdometryPipeline& operator=(const OdometryPipeline&) = delete;

  /// Pose of the first frame (default identity); call before the first process().
  void setInitialPose(const Eigen::Isometry3d& pose);
  /// Replaces the weight function (e.g. a custom policy without a plugin); the weight-mass columns
  /// then stay 0. An empty function means uniform weights.
  void setWeightFunction(SemanticICP<ScanPoint>::WeightFunction function);
  /// Sweep duration used for deskewing (s); the config's scan_period until set.
  void setFramePeriod(double seconds);

  /// Registers one scan (sensor frame) and returns what happened; never throws for bad geometry.
  FrameResult process(const Cloud& scan, std::size_t frame);

  [[nodiscard]] const Eigen::Isometry3d& pose() const { return pose_; }
  [[nodiscard]] const map::VoxelMap& localMap() const { return *map_; }
  [[nodiscard]] double threshold() const { return threshold_.value(); }

 private:
  struct Subsets {
    Cloud map_points;
    Cloud source;
  };
  struct Registration {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d start = Eigen::Isometry3d::Identity();  // the guess ICP started from
    FallbackReason reason = FallbackReason::none;
    EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  };

  [[nodiscard]] Subsets preprocess(const Cloud& scan, const Eigen::Isometry3d& predicted_motion) const;
  Registration registerScan(const Cloud& source, const Eigen::Isometry3d& prediction, std::size_t frame,
                            FrameResult& result);
  /// One ICP run from `start`, checked against `start`; does not touch the pipeline's state.
  Registration registerFrom(const Cloud& source, const Eigen::Isometry3d& start, std::size_t frame,
                            FrameResult& result);
  /// While the velocity is unknown: ICP from forward offsets too, keeping the best overlap (startup_search.cpp).
  Registration registerAtStartup(const Cloud& source, const Eigen::Isometry3d& prediction, std::size_t frame,
                                 FrameResult& result);
  /// Σ min(d², cap²) over source points within max_range of the sensor, placed at `pose`; d = distance
  /// to the nearest map point.
  [[nodiscard]] double misfit(const Cloud& source, const Eigen::Isometry3d& pose, double cap, double max_range) const;
  [[nodiscard]] FallbackReason check(const Eigen::Isometry3d& registered, const Eigen::Isometry3d& prediction,
                                     std::size_t source_size, const FrameResult& result) const;
  void accept(const Eigen::Isometry3d& registered, const Eigen::Isometry3d& prediction);
  void updateMap(const Cloud& map_points, const Eigen::Isometry3d& pose, std::size_t frame);
  void resetMap();

  OdometryConfig config_;
  std::optional<WeightPipeline> weights_;
  std::shared_ptr<map::VoxelMap> map_;
  SemanticICP<ScanPoint> icp_;
  ConstantVelocityModel velocity_;
  AdaptiveThreshold threshold_;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  double frame_period_;
  int consecutive_failures_ = 0;
  bool velocity_known_ = false;  // false until a registration was accepted (and after a map reset)
  double inlier_ratio_average_ = 0.0;  // exponential average over accepted frames (0: none yet)
  bool started_ = false;
};

}  // namespace swicp::odometry
