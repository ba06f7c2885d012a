#pragma once
// What the pipeline reports about one frame (frames.csv's columns: swicp/output/frames_csv.hpp).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "swicp/core/label_map.hpp"

namespace swicp::odometry {

/// Why a frame's pose is the prediction instead of the registration result.
enum class FallbackReason : std::uint8_t {
  none,
  too_few_points,           // registration subset below odometry.min_points (empty or tiny scan)
  too_few_correspondences,  // below odometry.min_correspondences (incl. all weights zero)
  low_inlier_ratio,         // correspondences / points below odometry.min_inlier_ratio
  not_converged,            // only with odometry.require_convergence
  degenerate,               // the weighted Hessian leaves a direction unconstrained
  implausible_update,       // result too far from the prediction (jump / wrong place)
  unlike_recent_frames,     // the recovery search's best result leaves a residual far above recent frames
  non_finite,               // NaN/Inf or non-rigid result
  weight_error,             // the weight pipeline reported an error
  registration_error,       // the registration threw
};

std::string_view fallbackReasonName(FallbackReason reason);

/// What the calibrator knows after a frame (elevation_calibration.hpp; frames.csv's elevation_* columns).
struct ElevationBiasEstimate {
  double estimate_deg = 0.0;  // the correction the pairs call for (0 before the first pair)
  double sigma_deg = 0.0;     // its standard uncertainty (0 before the first pair)
  double spread_deg = 0.0;    // how far single pairs scatter about it (weighted standard deviation)
  std::size_t pairs = 0;      // scan pairs measured so far
  double applied_deg = 0.0;   // the correction added to odometry.vertical_angle_correction for the next scan
};

struct FrameResult {
  std::size_t frame = 0;
  std::size_t points_in = 0;        // returns in the file
  std::size_t points_used = 0;      // points handed to the registration
  double registration_voxel = 0.0;  // m; the voxel they were taken with (0 before the sizes are resolved)
  std::size_t correspondences = 0;
  int iterations = 0;
  std::array<double, kCategoryCount> category_weight_mass{};  // Σ final weight per scan-label category
  double runtime_ms = 0.0;  // wall time of OdometryPipeline::process (scan reading excluded)
  double cpu_ms = 0.0;      // process CPU time over the same span, all threads: what a loaded machine cannot inflate
  bool fallback = false;
  FallbackReason reason = FallbackReason::none;
  bool degenerate = false;
  bool map_reset = false;          // the map was restarted from this frame
  double threshold = 0.0;          // correspondence distance used (m)
  double rms_residual = 0.0;       // m
  double eigen_ratio = 0.0;        // smallest / largest eigenvalue of the last ICP system (conditioning)
  double translation_sigma = 0.0;  // predicted 1-σ translation error of that system (m; RegistrationReport)
  bool recovered = false;          // accepted from a hypothesis other than the prediction (recovery_search.cpp)
  std::string hypothesis =
      "prediction";    // where the accepted ICP started: prediction, zero_motion, yaw+20, forward_1.5, ...
  std::string detail;  // the registration's own failure message, when it gave one
  /// The weight stages' reported state after this frame (WeightPipeline::stateReport), e.g. adapted weights.
  std::vector<std::pair<std::string, double>> weight_state;
  ElevationBiasEstimate elevation;  // odometry.elevation_calibration's state after this frame (zeros when off)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // sensor pose in the (LiDAR) world frame
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};

}  // namespace swicp::odometry
