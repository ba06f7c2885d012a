#pragma once
// Motion model pieces: constant-velocity prediction, the size of a pose correction, and the adaptive
// correspondence threshold of KISS-ICP (Vizzo et al., RA-L 2023, Sec. III-C): the threshold follows
// the spread of the recent deviations between the prediction and the registered pose.
#include <cstddef>

#include <Eigen/Geometry>

namespace swicp::odometry {

/// Translation (m) and rotation (rad) of a rigid correction.
struct CorrectionSize {
  double translation = 0.0;
  double rotation = 0.0;
};

CorrectionSize correctionSize(const Eigen::Isometry3d& delta);

/// True when every coefficient is finite and the rotation part is orthonormal with det +1.
bool isValidPose(const Eigen::Isometry3d& pose);

/// Constant velocity: the last frame-to-frame motion is assumed to repeat.
class ConstantVelocityModel {
 public:
  /// Motion of the next frame (identity until a frame has been accepted).
  [[nodiscard]] const Eigen::Isometry3d& predictedMotion() const { return motion_; }
  void update(const Eigen::Isometry3d& previous_pose, const Eigen::Isometry3d& current_pose);
  void reset() { motion_.setIdentity(); }

 private:
  Eigen::Isometry3d motion_ = Eigen::Isometry3d::Identity();
};

/// KISS-ICP's adaptive threshold: the point deviation a pose correction causes at range `max_range`
/// (≈ 2·r·sin(θ/2) + |t|), accumulated over frames that moved at least `min_motion`; the threshold is
/// 3σ of those deviations, clamped to [min_threshold, max_threshold].
class AdaptiveThreshold {
 public:
  AdaptiveThreshold(double initial, double min_threshold, double max_threshold, double min_motion, double max_range);

  [[nodiscard]] double value() const;
  /// `correction` = prediction^-1 * registered pose, `motion` = the frame's motion.
  void update(const Eigen::Isometry3d& correction, const Eigen::Isometry3d& motion);
  void reset();

 private:
  double initial_;
  double min_threshold_;
  double max_threshold_;
  double min_motion_;
  double max_range_;
  double sum_squared_ = 0.0;
  std::size_t samples_ = 0;
};

}  // namespace swicp::odometry
