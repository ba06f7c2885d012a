#pragma once
// Hand-built trajectories with known errors for the metric tests (camera frame: z forward, y down).
#include <Eigen/Geometry>

#include "swicp/eval/kitti_metric.hpp"

namespace swicp::test {

inline Eigen::Isometry3d yawStep(double yaw_rad, double forward_m) {
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  step.translation() = Eigen::Vector3d(0, 0, forward_m);
  return step;
}

/// Poses composed from a fixed relative step: T_0 = I, T_i = T_{i-1} · step.
inline eval::Trajectory integrate(std::size_t count, const Eigen::Isometry3d& step) {
  eval::Trajectory poses{Eigen::Isometry3d::Identity()};
  while (poses.size() < count) poses.push_back(poses.back() * step);
  return poses;
}

/// A gently curving drive (so the tests are not only about straight lines), `step_m` per frame.
inline eval::Trajectory curvyDrive(std::size_t count, double step_m) {
  eval::Trajectory poses{Eigen::Isometry3d::Identity()};
  for (std::size_t i = 1; i < count; ++i) {
    const double yaw = 0.004 * std::sin(0.01 * static_cast<double>(i));
    Eigen::Isometry3d step = yawStep(yaw, step_m);
    step.translation().y() = 0.002 * std::cos(0.03 * static_cast<double>(i));
    poses.push_back(poses.back() * step);
  }
  return poses;
}

}  // namespace swicp::test
