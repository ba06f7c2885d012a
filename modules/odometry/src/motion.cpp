#include "swicp/odometry/motion.hpp"

#include <algorithm>
#include <cmath>

#include "swicp/core/rotation.hpp"

namespace swicp::odometry {

CorrectionSize correctionSize(const Eigen::Isometry3d& delta) {
  return {delta.translation().norm(), rotationAngle(delta.rotation())};
}

bool isValidPose(const Eigen::Isometry3d& pose) {
  if (!pose.matrix().allFinite()) return false;
  const Eigen::Matrix3d r = pose.linear();
  return (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6 && std::abs(r.determinant() - 1.0) < 1e-6;
}

Eigen::Isometry3d scaledMotion(const Eigen::Isometry3d& motion, double factor) {
  if (factor == 1.0) return motion;
  const Eigen::AngleAxisd rotation(motion.rotation());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(factor * rotation.angle(), rotation.axis()).toRotationMatrix();
  out.translation() = factor * motion.translation();
  return out;
}

Eigen::Isometry3d ConstantVelocityModel::predictedMotion(double interval) const {
  if (!(interval > 0.0) || !(interval_ > 0.0)) return motion_;
  const double ratio = interval / interval_;
  // Equal intervals (a steady 10 Hz stream) keep the per-frame prediction exactly.
  if (std::abs(ratio - 1.0) < 1e-6) return motion_;
  return scaledMotion(motion_, std::min(ratio, kMaxExtrapolation));
}

void ConstantVelocityModel::update(const Eigen::Isometry3d& previous_pose, const Eigen::Isometry3d& current_pose,
                                   double interval) {
  motion_ = previous_pose.inverse() * current_pose;
  interval_ = interval;
}

AdaptiveThreshold::AdaptiveThreshold(double initial, double min_threshold, double max_threshold, double min_motion,
                                     double max_range)
    : initial_(initial),
      min_threshold_(min_threshold),
      max_threshold_(max_threshold),
      min_motion_(min_motion),
      max_range_(max_range) {}

double AdaptiveThreshold::value() const {
  if (samples_ == 0) return std::clamp(initial_, min_threshold_, max_threshold_);
  const double sigma = std::sqrt(sum_squared_ / static_cast<double>(samples_));
  return std::clamp(3.0 * sigma, min_threshold_, max_threshold_);
}

void AdaptiveThreshold::update(const Eigen::Isometry3d& correction, const Eigen::Isometry3d& motion) {
  if (motion.translation().norm() < min_motion_) return;
  const CorrectionSize size = correctionSize(correction);
  const double deviation = 2.0 * max_range_ * std::sin(size.rotation / 2.0) + size.translation;
  if (!std::isfinite(deviation)) return;
  sum_squared_ += deviation * deviation;
  ++samples_;
}

void AdaptiveThreshold::reset() {
  sum_squared_ = 0.0;
  samples_ = 0;
}

}  // namespace swicp::odometry
