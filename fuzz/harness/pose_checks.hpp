#pragma once
// What every accepted pose must be: finite, a rotation within io::kRotationTolerance, last row 0 0 0 1.
#include <string>

#include <Eigen/Geometry>

#include "registry.hpp"
#include "swicp/io/poses.hpp"

namespace swicp::fuzz {

inline void requireRigid(const Eigen::Isometry3d& pose, const std::string& what) {
  require(pose.matrix().allFinite(), what + ": non-finite pose");
  const Eigen::Matrix3d R = pose.linear();
  require((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() <= io::kRotationTolerance,
          what + ": rotation not orthonormal");
  require(R.determinant() > 0.0, what + ": reflection accepted");
  require(pose.matrix().row(3) == Eigen::RowVector4d(0, 0, 0, 1), what + ": last row not 0 0 0 1");
}

}  // namespace swicp::fuzz
