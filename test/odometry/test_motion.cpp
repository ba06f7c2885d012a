#include <gtest/gtest.h>

#include <cmath>

#include "swicp/odometry/motion.hpp"

namespace {

using swicp::odometry::AdaptiveThreshold;
using swicp::odometry::ConstantVelocityModel;

Eigen::Isometry3d pose(double x, double yaw) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translate(Eigen::Vector3d(x, 0, 0));
  p.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return p;
}

TEST(ConstantVelocity, RepeatsTheLastMotion) {
  ConstantVelocityModel model;
  EXPECT_TRUE(model.predictedMotion(0.1).isApprox(Eigen::Isometry3d::Identity()));
  model.update(pose(1.0, 0.1), pose(1.0, 0.1) * pose(0.8, 0.02), 0.1);
  EXPECT_TRUE(model.predictedMotion(0.1).isApprox(pose(0.8, 0.02), 1e-12));
  // An unknown interval means "one observed interval".
  EXPECT_TRUE(model.predictedMotion(0.0).isApprox(pose(0.8, 0.02), 1e-12));
}

// Keyframes and dropped frames: the motion is per second, not per frame.
TEST(ConstantVelocity, RescalesToTheNextIntervalAndBoundsTheExtrapolation) {
  ConstantVelocityModel model;
  model.update(Eigen::Isometry3d::Identity(),
               pose(1.0, 0.0) * Eigen::Isometry3d(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ())), 0.5);
  const Eigen::Isometry3d twice = model.predictedMotion(1.0);
  EXPECT_NEAR(twice.translation().x(), 2.0, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(twice.rotation()).angle(), 0.2, 1e-12);
  const Eigen::Isometry3d half = model.predictedMotion(0.25);
  EXPECT_NEAR(half.translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(half.rotation()).angle(), 0.05, 1e-12);
  // A 20 s gap after 0.5 s frames: 40 intervals ahead; absurd frame times are bounded.
  EXPECT_NEAR(model.predictedMotion(20.0).translation().x(), 40.0, 1e-9);
  const Eigen::Isometry3d absurd = model.predictedMotion(1e6);
  EXPECT_NEAR(absurd.translation().x(), ConstantVelocityModel::kMaxExtrapolation, 1e-9);
}

TEST(CorrectionSize, MeasuresTranslationAndAngle) {
  const auto size = swicp::odometry::correctionSize(pose(0.5, 0.2));
  EXPECT_NEAR(size.translation, 0.5, 1e-12);
  EXPECT_NEAR(size.rotation, 0.2, 1e-9);
}

TEST(IsValidPose, RejectsNanAndNonRigid) {
  EXPECT_TRUE(swicp::odometry::isValidPose(pose(1, 0.3)));
  Eigen::Isometry3d bad = pose(1, 0.3);
  bad.matrix()(0, 3) = std::nan("");
  EXPECT_FALSE(swicp::odometry::isValidPose(bad));
  Eigen::Isometry3d scaled = pose(1, 0.3);
  scaled.linear() *= 1.1;
  EXPECT_FALSE(swicp::odometry::isValidPose(scaled));
}

TEST(AdaptiveThreshold, StartsAtInitialThenFollowsThreeSigma) {
  AdaptiveThreshold threshold(2.0, 0.1, 5.0, 0.1, 100.0);
  EXPECT_DOUBLE_EQ(threshold.value(), 2.0);
  // A slow frame is ignored.
  threshold.update(pose(0.3, 0.0), pose(0.01, 0.0));
  EXPECT_DOUBLE_EQ(threshold.value(), 2.0);
  // Pure translation corrections of 0.1 and 0.2 m: σ = sqrt((0.01+0.04)/2), threshold = 3σ.
  threshold.update(pose(0.1, 0.0), pose(1.0, 0.0));
  threshold.update(pose(0.2, 0.0), pose(1.0, 0.0));
  EXPECT_NEAR(threshold.value(), 3.0 * std::sqrt(0.025), 1e-12);
  // A rotation error counts at max range: 2·100·sin(0.0005) ≈ 0.1 m.
  AdaptiveThreshold rotational(2.0, 0.01, 5.0, 0.1, 100.0);
  rotational.update(pose(0.0, 0.001), pose(1.0, 0.0));
  EXPECT_NEAR(rotational.value(), 3.0 * 0.1, 1e-6);
}

TEST(AdaptiveThreshold, IsClamped) {
  AdaptiveThreshold threshold(2.0, 0.5, 3.0, 0.0, 100.0);
  threshold.update(pose(0.001, 0.0), pose(1.0, 0.0));
  EXPECT_DOUBLE_EQ(threshold.value(), 0.5);
  threshold.reset();
  threshold.update(pose(10.0, 0.0), pose(1.0, 0.0));
  EXPECT_DOUBLE_EQ(threshold.value(), 3.0);
}

}  // namespace
