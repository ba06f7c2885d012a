#pragma once
// The per-frame odometry pipeline (scan-to-local-map):
//   range crop -> deskew (when the scan has per-point times) -> label-preserving voxel subsets (map,
//   registration; `auto` sizes from the first scan, scan_scale.hpp) -> constant-velocity prediction
//   (in time: irregular frame intervals rescale it) -> SemanticICP against the VoxelMap with the
//   WeightPipeline as weight function -> support checks -> a poorly supported result is retried from
//   other hypotheses (recovery_search.cpp) -> accept, or fall back to the prediction and flag -> map
//   update -> prune beyond the map radius.
// Acceptance comes from support (inlier ratio, its recent average), never from the size of the motion:
// a hand-held sensor turns 50° between keyframes and a car covers 60 m between sparse ones.
// Poses chain in double precision: T_t = T_{t-1} · ΔT (LiDAR frame). No pose that is not finite and
// rigid is ever accepted.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "swicp/map/voxel_map.hpp"
#include "swicp/odometry/config.hpp"
#include "swicp/odometry/elevation_calibration.hpp"
#include "swicp/odometry/frame_result.hpp"
#include "swicp/odometry/motion.hpp"
#include "swicp/odometry/preprocess.hpp"
#include "swicp/odometry/pseudo_classes.hpp"
#include "swicp/odometry/scan_scale.hpp"
#include "swicp/registration/semantic_icp.hpp"
#include "swicp/weighting/weight_pipeline.hpp"

namespace swicp::odometry {

class OdometryPipeline {
 public:
  /// `weights` may be empty (uniform weights). `threads` = correspondence-search threads, 0 = every
  /// hardware thread (results do not depend on it).
  OdometryPipeline(const OdometryConfig& config, std::optional<WeightPipeline> weights, unsigned threads = 1);
  ~OdometryPipeline();
  OdometryPipeline(const OdometryPipeline&) = delete;
  OdometryPipeline& operator=(const OdometryPipeline&) = delete;

  /// Pose of the first frame (default identity); call before the first process().
  void setInitialPose(const Eigen::Isometry3d& pose);
  /// Replaces the weight function (e.g. a custom policy without a plugin); the weight-mass columns
  /// then stay 0. An empty function means uniform weights.
  void setWeightFunction(SemanticICP<ScanPoint>::WeightFunction function);
  /// Time since the previous frame (s), for the prediction and deskewing; the config's scan_period
  /// until set. Call before each process() when frame times are known (times.txt, timestamps).
  void setFramePeriod(double seconds);

  /// The dataset's ontology, whose classes the geometric pseudo-classes become (odometry.pseudo_classes);
  /// SemanticKITTI's until set.
  void setOntology(const LabelMap& labels);

  /// Registers one scan (sensor frame) and returns what happened; never throws for bad geometry.
  FrameResult process(const Cloud& scan, std::size_t frame);

  /// The last frame's pose at odometry.deskew_reference (what FrameResult::pose reports).
  [[nodiscard]] const Eigen::Isometry3d& pose() const { return reported_pose_; }
  [[nodiscard]] const map::VoxelMap& localMap() const { return *map_; }
  [[nodiscard]] double threshold() const { return threshold_.value(); }
  /// The sizes in use (resolved `auto` values); unset until the first usable scan.
  [[nodiscard]] const std::optional<ScanScale>& scanScale() const { return scale_; }

 private:
  struct Subsets {
    Cloud map_points;
    Cloud source;
    double time = 0.0;  // s after the sweep start at which the points are expressed (0: not de-skewed)
  };
  struct Registration {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d start = Eigen::Isometry3d::Identity();  // the guess ICP started from
    FallbackReason reason = FallbackReason::none;
    bool converged = false;
    std::optional<Eigen::Isometry3d> icp_result;  // what ICP returned, accepted or not (when finite)
    std::string hypothesis = "prediction";        // where the winning ICP started (recovery_search.cpp)
    EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  };
  /// One starting guess of the recovery search.
  struct Hypothesis {
    std::string name;
    Eigen::Isometry3d start;
    EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  };
  /// How one ICP run is set up.
  struct IcpRun {
    double threshold;  // m
    int max_iterations;
  };

  [[nodiscard]] Subsets preprocess(const Cloud& scan, const Eigen::Isometry3d& predicted_motion) const;
  void resolveScale(const Cloud& scan);
  /// Degrees added to every return's elevation: the configured correction plus the online estimate.
  [[nodiscard]] double verticalCorrection() const;
  Registration registerScan(const Cloud& source, const Eigen::Isometry3d& prediction, std::size_t frame,
                            FrameResult& result);
  /// One ICP run from `start`, checked against `prediction`; does not touch the pipeline's state.
  Registration registerFrom(const Cloud& source, const Eigen::Isometry3d& start, const Eigen::Isometry3d& prediction,
                            const IcpRun& run, std::size_t frame, FrameResult& result);
  /// A capped run continued from where it stopped, for another max_iterations (pipeline.cpp).
  Registration continueCapped(const Cloud& source, const Registration& capped, const Eigen::Isometry3d& prediction,
                              std::size_t frame, FrameResult& result);
  [[nodiscard]] IcpRun normalRun() const;
  /// Range (m) at which a rotation error is measured (adaptive threshold, recovery trigger).
  [[nodiscard]] double rotationLever() const;
  /// True when `outcome` should be verified against other hypotheses (recovery_search.cpp).
  [[nodiscard]] bool poorlySupported(const Registration& outcome, const Eigen::Isometry3d& prediction,
                                     std::size_t source_size, const FrameResult& result) const;
  /// The inlier ratio a good registration should reach: the recent average, scaled by the overlap the
  /// predicted motion leaves.
  [[nodiscard]] double expectedInlierRatio(const Eigen::Isometry3d& prediction) const;
  /// True when `prediction` lies farther from the last registered pose than the scan reaches.
  [[nodiscard]] bool beyondMapReach(const Eigen::Isometry3d& prediction) const;
  /// The hypotheses besides the prediction: forward offsets while the velocity is unknown, zero and
  /// rescaled motion, rotations about each axis.
  [[nodiscard]] std::vector<Hypothesis> hypotheses(const Eigen::Isometry3d& prediction, bool startup_offsets) const;
  /// Registers from every hypothesis (coarse, widened distance, on a subsample), refines the best ones
  /// and returns the best-fitting accepted result, or `primary` when nothing fits better.
  Registration searchHypotheses(const Cloud& source, const Eigen::Isometry3d& prediction,
                                const std::vector<Hypothesis>& candidates, const Registration& primary,
                                const FrameResult& primary_result, std::size_t frame, FrameResult& result);
  /// The occupancy correlation's start (startup_shift.hpp) when the forward offsets within `reach` do
  /// not cover it: a platform at speed whose sensor's +x is not its direction of travel.
  [[nodiscard]] std::optional<Hypothesis> shiftedStart(const Cloud& source, const Eigen::Isometry3d& prediction,
                                                       double reach) const;
  /// While the velocity is unknown: ICP from forward offsets too, keeping the best overlap.
  Registration registerAtStartup(const Cloud& source, const Eigen::Isometry3d& prediction, std::size_t frame,
                                 FrameResult& result);
  /// Σ min(d², cap²) over source points within max_range of the sensor, placed at `pose`; d = distance
  /// to the nearest map point.
  [[nodiscard]] double misfit(const Cloud& source, const Eigen::Isometry3d& pose, double cap, double max_range) const;
  [[nodiscard]] double misfitCap() const;
  /// Mean capped squared distance over the scan points that land near the map, and their fraction.
  struct OverlapFit {
    double mean = 0.0;
    double observed_fraction = 0.0;
  };
  [[nodiscard]] OverlapFit overlapFit(const Cloud& source, const Eigen::Isometry3d& pose, double cap) const;
  [[nodiscard]] FallbackReason check(const Eigen::Isometry3d& registered, const Eigen::Isometry3d& prediction,
                                     std::size_t source_size, bool converged, const FrameResult& result) const;
  void accept(const Eigen::Isometry3d& registered, const Eigen::Isometry3d& prediction);
  /// elevation_->observe() with subsets at the first scan's sizes, whatever the density controller chose.
  void observeElevation(const Subsets& subsets);
  void updateMap(const Cloud& map_points, const Eigen::Isometry3d& pose, std::size_t frame);
  void resetMap();
  /// Timed scans inserted before any velocity was known went into the map distorted; once it is known
  /// the map is rebuilt from them de-skewed (otherwise every later, de-skewed scan is registered against
  /// a distorted map, and the velocity error feeds back into the next deskew).
  void rememberUndeskewed(const Cloud& map_points, std::size_t frame);
  void redeskewStartupFrames();
  /// pose_ is the pose at the time its scan's points are expressed in (the middle of a de-skewed sweep:
  /// de-skewing to the sweep's start biases the registration by half the velocity error, which the
  /// next deskew feeds back as an oscillation that grows); this is the pose at deskew_reference.
  [[nodiscard]] Eigen::Isometry3d poseAtReference() const;

  OdometryConfig config_;
  std::optional<WeightPipeline> weights_;
  std::optional<PseudoClassifier> pseudo_classes_;  // set when odometry.pseudo_classes is on
  FreeSpaceHistory free_space_;                     // recent scans, for the pseudo-classes' change test
  std::optional<ElevationCalibrator> elevation_;    // odometry.elevation_calibration on or auto, once scaled
  double clock_ = 0.0;                              // s since the first frame, from the frame periods
  std::shared_ptr<map::VoxelMap> map_;
  SemanticICP<ScanPoint> icp_;
  ConstantVelocityModel velocity_;
  AdaptiveThreshold threshold_;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last_registered_ = Eigen::Isometry3d::Identity();  // last pose the map agreed with
  Eigen::Isometry3d reported_pose_ = Eigen::Isometry3d::Identity();    // pose_ at deskew_reference
  double pose_time_ = 0.0;  // s after its sweep's start at which pose_ holds (0 until a deskew)
  bool deskewing_ = false;  // timed scans are de-skewed: set once a velocity was known (never unset)
  double frame_period_;
  int consecutive_failures_ = 0;
  bool velocity_known_ = false;  // false until a registration was accepted (and after a map reset)
  struct InsertedFrame {
    Cloud map_points;  // sensor frame, with per-point times, not de-skewed
    Eigen::Isometry3d pose;
    std::size_t frame;
    double time;  // s after the sweep start to de-skew to
  };
  std::vector<InsertedFrame> undeskewed_;     // see rememberUndeskewed()
  double inlier_ratio_average_ = 0.0;         // exponential average over accepted frames (0: none yet)
  double rms_average_ = 0.0;                  // likewise for the rms point-to-plane residual
  std::optional<ScanScale> scale_;            // resolved sizes, from the first usable scan
  std::optional<DensityController> density_;  // refines scale_ by odometry.target_precision, once resolved
  bool started_ = false;
};

}  // namespace swicp::odometry
