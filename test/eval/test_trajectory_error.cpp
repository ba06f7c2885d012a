// Per-frame RPE and ATE after rigid alignment, on cases with hand-computed answers.
#include <gtest/gtest.h>

#include <cmath>

#include "swicp/core/error.hpp"
#include "swicp/eval/trajectory_error.hpp"
#include "trajectories.hpp"

namespace {

using swicp::eval::kPi;
using swicp::eval::Trajectory;
using swicp::test::integrate;
using swicp::test::yawStep;

TEST(RelativePoseError, TenPercentLongStepsGiveTenCentimetresPerMetreStep) {
  const Trajectory gt = integrate(12, yawStep(0, 1.0));
  const Trajectory est = integrate(12, yawStep(0, 1.1));
  const auto rpe = swicp::eval::relativePoseError(gt, est);
  ASSERT_EQ(rpe.translation_m.count, 11U);
  EXPECT_NEAR(rpe.translation_m.rmse, 0.1, 1e-12);
  EXPECT_NEAR(rpe.translation_m.max, 0.1, 1e-12);
  EXPECT_NEAR(rpe.rotation_deg.max, 0.0, 1e-9);
}

TEST(RelativePoseError, YawBiasPerFrameIsThePerFrameRotationError) {
  const Trajectory gt = integrate(20, yawStep(0.01, 0.8));
  const Trajectory est = integrate(20, yawStep(0.01 + 0.002, 0.8));
  const auto rpe = swicp::eval::relativePoseError(gt, est);
  EXPECT_NEAR(rpe.rotation_deg.mean, 0.002 * 180.0 / kPi, 1e-9);
  EXPECT_NEAR(rpe.rotation_deg.median, 0.002 * 180.0 / kPi, 1e-9);
  EXPECT_NEAR(rpe.translation_m.max, 0.0, 1e-12) << "same step translation in each local frame";
}

TEST(RelativePoseError, SinglePoseHasNoPairs) {
  const Trajectory one{Eigen::Isometry3d::Identity()};
  const auto rpe = swicp::eval::relativePoseError(one, one);
  EXPECT_EQ(rpe.translation_m.count, 0U);
  EXPECT_EQ(rpe.translation_m.rmse, 0.0);
}

TEST(AbsoluteTrajectoryError, RigidlyMovedEstimateAlignsToZero) {
  const Trajectory gt = swicp::test::curvyDrive(200, 1.0);
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  offset.translation() = Eigen::Vector3d(5, -3, 12);
  Trajectory est;
  for (const auto& T : gt) est.push_back(offset * T);
  const auto ate = swicp::eval::absoluteTrajectoryError(gt, est);
  EXPECT_LT(ate.position_m.max, 1e-9);
  EXPECT_TRUE(ate.alignment.isApprox(offset.inverse(), 1e-9));
}

TEST(AbsoluteTrajectoryError, OffsetsNoRigidMotionCanRemoveStay) {
  // Corners of a square in the x-y plane with a saddle of ±0.1 m in z: the offsets have zero mean and
  // zero correlation with x and y, so the cross-covariance equals gt's own and the best rigid
  // alignment is the identity; every residual is 0.1 m.
  const double h[4][3] = {{1, 1, 0.1}, {-1, -1, 0.1}, {1, -1, -0.1}, {-1, 1, -0.1}};
  Trajectory gt, est;
  for (const auto& c : h) {
    gt.push_back(Eigen::Isometry3d(Eigen::Translation3d(c[0], c[1], 0)));
    est.push_back(Eigen::Isometry3d(Eigen::Translation3d(c[0], c[1], c[2])));
  }
  const auto ate = swicp::eval::absoluteTrajectoryError(gt, est);
  EXPECT_NEAR(ate.position_m.rmse, 0.1, 1e-12);
  EXPECT_NEAR(ate.position_m.max, 0.1, 1e-12);
  EXPECT_TRUE(ate.alignment.isApprox(Eigen::Isometry3d::Identity(), 1e-12));
}

TEST(AbsoluteTrajectoryError, NoScaleIsFitted) {
  // est is gt scaled by 2 about the origin along a line: with scale fitting the error would be 0.
  const Trajectory gt = integrate(11, yawStep(0, 1.0));  // z = 0..10
  Trajectory est;
  for (const auto& T : gt) est.push_back(Eigen::Isometry3d(Eigen::Translation3d(2.0 * T.translation())));
  const auto ate = swicp::eval::absoluteTrajectoryError(gt, est);
  // Best rigid fit: centroids coincide, residual |z_i - 5| (the spread difference), rmse = sqrt(10).
  EXPECT_NEAR(ate.position_m.rmse, std::sqrt(10.0), 1e-9);
}

TEST(AbsoluteTrajectoryError, SinglePoseAlignsByTranslation) {
  const Trajectory gt{Eigen::Isometry3d(Eigen::Translation3d(1, 2, 3))};
  const Trajectory est{Eigen::Isometry3d(Eigen::Translation3d(-4, 0, 9))};
  const auto ate = swicp::eval::absoluteTrajectoryError(gt, est);
  EXPECT_EQ(ate.position_m.count, 1U);
  EXPECT_NEAR(ate.position_m.rmse, 0.0, 1e-12);
  EXPECT_TRUE(std::isfinite(ate.alignment.matrix().sum()));
}

TEST(ErrorStats, MedianOfEvenCountAveragesTheMiddlePair) {
  const auto stats = swicp::eval::summarizeErrors({4, 1, 3, 2});
  EXPECT_DOUBLE_EQ(stats.median, 2.5);
  EXPECT_DOUBLE_EQ(stats.mean, 2.5);
  EXPECT_DOUBLE_EQ(stats.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(stats.max, 4.0);
}

}  // namespace
