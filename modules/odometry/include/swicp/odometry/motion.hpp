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

/// Constant velocity in time, not per frame: the last accepted motion and the time it took. Keyframes
/// and dropped frames come at irregular intervals (a real OS1-64 keyframe stream: 0.1-21 s apart), so
/// the next motion is the last one rescaled to the next interval. On those keyframes the rescaled
/// motion predicts the next one ~7x better in the median than the per-frame one (0.20 vs 1.36 m); a
/// vehicle that stopped during a long gap is what the recovery search (zero motion, other scalings,
/// the per-frame motion) is for. Extrapolation is bounded to kMaxExtrapolation observed intervals only
/// against absurd frame times.
class ConstantVelocityModel {
 public:
  static constexpr double kMaxExtrapolation = 100.0;

  /// Motion expected over the next `interval` seconds (identity until a frame has been accepted).
  /// A non-positive or unknown interval means "one observed interval" (the per-frame model).
  [[nodiscard]] Eigen::Isometry3d predictedMotion(double interval) const;
  /// The last observed motion and how long it took (s; <= 0 when unknown).
  void update(const Eigen::Isometry3d& previous_pose, const Eigen::Isometry3d& current_pose, double interval);
  void reset() { motion_.setIdentity(), interval_ = 0.0; }
  [[nodiscard]] const Eigen::Isometry3d& lastMotion() const { return motion_; }

 private:
  Eigen::Isometry3d motion_ = Eigen::Isometry3d::Identity();
  double interval_ = 0.0;
};

/// `motion` scaled by `factor` along its screw-free interpolation: rotation angle and translation both
/// times `factor` (factor 1 returns `motion` unchanged, bit for bit).
Eigen::Isometry3d scaledMotion(const Eigen::Isometry3d& motion, double factor);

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
