#pragma once
// The one way to measure how far a rotation turns, used by the registration's convergence test, the
// odometry's correction sizes and the evaluation's errors; and the one way to turn a rotation vector
// into a rotation, used by every Gauss-Newton step on SE(3).
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace swicp {

/// Rotation angle (rad) in [0, π] of a rotation matrix, as atan2(‖vee(R − Rᵀ)‖/2, (trace − 1)/2): equal to
/// acos((trace − 1)/2) for exact rotations, but acos is ill-conditioned near 0, where a 1e-7 deviation
/// from orthonormality (7-digit pose files, float registration output) would read as 0.02 degrees.
inline double rotationAngle(const Eigen::Matrix3d& r) {
  const Eigen::Vector3d axis_sin(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return std::atan2(0.5 * axis_sin.norm(), 0.5 * (r.trace() - 1.0));
}

/// The rotation by |omega| rad about omega's direction (the exponential map of so(3)); identity for 0.
inline Eigen::Matrix3d rotationFromVector(const Eigen::Vector3d& omega) {
  const double angle = omega.norm();
  if (!(angle > 0.0)) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
}

}  // namespace swicp
