#pragma once
// Error measures for runs of any length (the KITTI metric needs >= 100 m):
//  - RPE: per consecutive frame pair, E_i = (T_est,i−1⁻¹ T_est,i)⁻¹ (T_gt,i−1⁻¹ T_gt,i);
//    translation ‖t(E_i)‖ in m, rotation angle(E_i) in degrees.
//  - ATE: est positions rigidly aligned to gt positions (Umeyama/Horn least squares, rotation +
//    translation, no scale), then ‖p_gt − (R p_est + t)‖ per pose.
#include <cstddef>
#include <vector>

#include "swicp/eval/kitti_metric.hpp"

namespace swicp::eval {

struct ErrorStats {
  std::size_t count = 0;  // 0: no values, all fields 0
  double rmse = 0;
  double mean = 0;
  double median = 0;
  double max = 0;
};

ErrorStats summarizeErrors(std::vector<double> values);

struct RelativePoseError {
  ErrorStats translation_m;
  ErrorStats rotation_deg;
  std::vector<double> per_frame_translation_m;  // entry i-1 for the pair (i-1, i)
  std::vector<double> per_frame_rotation_deg;
};

struct AbsoluteTrajectoryError {
  ErrorStats position_m;
  Eigen::Isometry3d alignment = Eigen::Isometry3d::Identity();  // maps est positions onto gt
  std::vector<double> per_frame_m;
};

/// Throws swicp::Error when the pose counts differ.
RelativePoseError relativePoseError(const Trajectory& gt, const Trajectory& est);
AbsoluteTrajectoryError absoluteTrajectoryError(const Trajectory& gt, const Trajectory& est);
/// Rigid (no scale) least-squares alignment of est positions onto gt positions.
Eigen::Isometry3d alignRigid(const Trajectory& gt, const Trajectory& est);
/// Total ground-truth path length in metres (double precision).
double pathLength(const Trajectory& gt);

}  // namespace swicp::eval
