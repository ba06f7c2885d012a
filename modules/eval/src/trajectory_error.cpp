#include "swicp/eval/trajectory_error.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "swicp/core/error.hpp"

namespace swicp::eval {
namespace {

void requireSameCount(const Trajectory& gt, const Trajectory& est) {
  if (gt.size() != est.size()) {
    throw Error("pose count mismatch: ground truth has " + std::to_string(gt.size()) + " poses, estimate has " +
                std::to_string(est.size()));
  }
}

double median(std::vector<double> values) {
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid)));
}

}  // namespace

ErrorStats summarizeErrors(std::vector<double> values) {
  ErrorStats stats;
  stats.count = values.size();
  if (values.empty()) return stats;
  double sum = 0;
  double sum_sq = 0;
  for (const double v : values) {
    sum += v;
    sum_sq += v * v;
    stats.max = std::max(stats.max, v);
  }
  const auto n = static_cast<double>(values.size());
  stats.mean = sum / n;
  stats.rmse = std::sqrt(sum_sq / n);
  stats.median = median(std::move(values));
  return stats;
}

RelativePoseError relativePoseError(const Trajectory& gt, const Trajectory& est) {
  requireSameCount(gt, est);
  RelativePoseError rpe;
  for (std::size_t i = 1; i < gt.size(); ++i) {
    // General inverses, like the KITTI metric: pose files are rigid only to ~1e-7.
    const Eigen::Matrix4d step_gt = gt[i - 1].matrix().inverse() * gt[i].matrix();
    const Eigen::Matrix4d step_est = est[i - 1].matrix().inverse() * est[i].matrix();
    const Eigen::Matrix4d error = step_est.inverse() * step_gt;
    rpe.per_frame_translation_m.push_back(error.block<3, 1>(0, 3).norm());
    rpe.per_frame_rotation_deg.push_back(rotationAngle(error.block<3, 3>(0, 0)) * 180.0 / kPi);
  }
  rpe.translation_m = summarizeErrors(rpe.per_frame_translation_m);
  rpe.rotation_deg = summarizeErrors(rpe.per_frame_rotation_deg);
  return rpe;
}

Eigen::Isometry3d alignRigid(const Trajectory& gt, const Trajectory& est) {
  requireSameCount(gt, est);
  Eigen::Isometry3d alignment = Eigen::Isometry3d::Identity();
  if (gt.empty()) return alignment;
  Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(est.size()));
  Eigen::Matrix3Xd dst(3, static_cast<Eigen::Index>(gt.size()));
  for (std::size_t i = 0; i < gt.size(); ++i) {
    src.col(static_cast<Eigen::Index>(i)) = est[i].translation();
    dst.col(static_cast<Eigen::Index>(i)) = gt[i].translation();
  }
  // Umeyama (1991) without scale = Horn's closed form: SVD of the cross-covariance, reflection-guarded.
  alignment.matrix() = Eigen::umeyama(src, dst, false);
  return alignment;
}

AbsoluteTrajectoryError absoluteTrajectoryError(const Trajectory& gt, const Trajectory& est) {
  AbsoluteTrajectoryError ate;
  ate.alignment = alignRigid(gt, est);
  for (std::size_t i = 0; i < gt.size(); ++i) {
    ate.per_frame_m.push_back((gt[i].translation() - ate.alignment * est[i].translation()).norm());
  }
  ate.position_m = summarizeErrors(ate.per_frame_m);
  return ate;
}

double pathLength(const Trajectory& gt) {
  double length = 0;
  for (std::size_t i = 1; i < gt.size(); ++i) length += (gt[i].translation() - gt[i - 1].translation()).norm();
  return length;
}

}  // namespace swicp::eval
