// Pose, calibration and timestamp files, and the LiDAR <-> camera frame conversion.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "swicp/io/poses.hpp"
#include "temp_dir.hpp"

namespace {

using swicp::io::Trajectory;
using swicp::test::errorOf;
using ::testing::HasSubstr;

class Poses : public swicp::test::TempDirTest {};

Eigen::Isometry3d pose(double yaw, double pitch, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

Trajectory sampleTrajectory() {
  Trajectory poses;
  for (int i = 0; i < 7; ++i) {
    poses.push_back(pose(0.3 * i, -0.05 * i, Eigen::Vector3d(1.1 * i, -0.2 * i * i, 0.01 * i)));
  }
  return poses;
}

// KITTI 00's Tr (velodyne -> left camera), as published in its calib.txt.
Eigen::Isometry3d kittiTr() {
  Eigen::Isometry3d Tr = Eigen::Isometry3d::Identity();
  Tr.matrix().topRows<3>() << 4.276802385584e-04, -9.999672484946e-01, -8.084491683471e-03, -1.198459927713e-02,
      -7.210626507497e-03, 8.081198471645e-03, -9.999413164504e-01, -5.403984729748e-02, 9.999738645903e-01,
      4.859485810390e-04, -7.206933692422e-03, -2.921968648686e-01;
  return Tr;
}

TEST_F(Poses, KittiRoundTripIsExactTo12Digits) {
  const Trajectory poses = sampleTrajectory();
  swicp::io::writeKittiPoses(path("p.txt"), poses);
  const Trajectory back = swicp::io::readKittiPoses(path("p.txt"));
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) EXPECT_TRUE(back[i].isApprox(poses[i], 1e-11)) << i;
}

TEST_F(Poses, LineWithElevenNumbersNamesFileAndLine) {
  writeText(path("p.txt"), "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n");
  const std::string message = errorOf([&] { (void)swicp::io::readKittiPoses(path("p.txt")); });
  EXPECT_THAT(message, HasSubstr(path("p.txt").string() + ":2: expected 12 numbers"));
  EXPECT_THAT(message, HasSubstr("found 11"));
}

TEST_F(Poses, GarbageTokenNamesLine) {
  writeText(path("p.txt"), "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 x\n");
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readKittiPoses(path("p.txt")); }),
              HasSubstr(":2: 'x' is not a finite number"));
  writeText(path("q.txt"), "1 0 0 nan 0 1 0 0 0 0 1 0\n");
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readKittiPoses(path("q.txt")); }), HasSubstr(":1: 'nan'"));
}

TEST_F(Poses, NonRigidRotationIsRejected) {
  writeText(path("scaled.txt"), "1 0 0 0 0 1 0 0 0 0 1 0\n1.01 0 0 0 0 1 0 0 0 0 1 0\n");
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readKittiPoses(path("scaled.txt")); }),
              HasSubstr(":2: rotation part is not orthonormal"));
  writeText(path("mirror.txt"), "-1 0 0 0 0 1 0 0 0 0 1 0\n");
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readKittiPoses(path("mirror.txt")); }),
              HasSubstr(":1: rotation part has det"));
}

TEST_F(Poses, ImplausiblyLargeTranslationIsRejected) {
  writeText(path("far.txt"), "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 3e12 0 1 0 0 0 0 1 0\n");
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readKittiPoses(path("far.txt")); }), HasSubstr(":2: translation"));
}

TEST_F(Poses, BlankLinesOnlyAllowedAtTheEnd) {
  writeText(path("trail.txt"), "1 0 0 0 0 1 0 0 0 0 1 0\n\n  \n");
  EXPECT_EQ(swicp::io::readKittiPoses(path("trail.txt")).size(), 1U);
  writeText(path("gap.txt"), "1 0 0 0 0 1 0 0 0 0 1 0\n\n1 0 0 0 0 1 0 0 0 0 1 0\n");
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readKittiPoses(path("gap.txt")); }), HasSubstr(":2: blank line"));
  writeText(path("empty.txt"), "");
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readKittiPoses(path("empty.txt")); }), HasSubstr("no poses"));
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readKittiPoses(path("missing.txt")); }), HasSubstr("no such file"));
}

TEST_F(Poses, StreamingWriterFlushesEveryPose) {
  const Trajectory poses = sampleTrajectory();
  swicp::io::KittiPoseWriter writer(path("stream.txt"));
  writer.append(poses[0]);
  writer.append(poses[1]);
  const Trajectory so_far = swicp::io::readKittiPoses(path("stream.txt"));  // while the writer is open
  ASSERT_EQ(so_far.size(), 2U);
  EXPECT_TRUE(so_far[1].isApprox(poses[1], 1e-11));
}

TEST_F(Poses, TumRoundTripAndTimestampCount) {
  const Trajectory poses = sampleTrajectory();
  std::vector<double> times;
  for (std::size_t i = 0; i < poses.size(); ++i) times.push_back(1.7e9 + 0.1 * static_cast<double>(i));
  swicp::io::writeTumPoses(path("t.txt"), poses, times);
  std::vector<double> times_back;
  const Trajectory back = swicp::io::readTumPoses(path("t.txt"), &times_back);
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_TRUE(back[i].isApprox(poses[i], 1e-8)) << i;
    EXPECT_NEAR(times_back[i], times[i], 1e-6) << "timestamps keep sub-microsecond precision";
  }
  times.pop_back();
  EXPECT_THAT(errorOf([&] { swicp::io::writeTumPoses(path("u.txt"), poses, times); }), HasSubstr("7 poses but 6"));
  swicp::io::TumPoseWriter writer(path("s.txt"));
  writer.append(poses[2], 4.5);
  EXPECT_TRUE(swicp::io::readTumPoses(path("s.txt"))[0].isApprox(poses[2], 1e-8));
}

TEST_F(Poses, CalibTrParsesAmongProjectionMatrices) {
  writeText(path("calib.txt"),
            "P0: 7.188560000000e+02 0 6.071928000000e+02 0 0 7.188560000000e+02 1.852157000000e+02 0 0 0 1 0\n"
            "Tr: " +
                swicp::io::kittiPoseLine(kittiTr()) + "\n");
  EXPECT_TRUE(swicp::io::readCalibTr(path("calib.txt")).isApprox(kittiTr(), 1e-12));
  swicp::io::writeCalib(path("w/calib.txt"), kittiTr());
  EXPECT_TRUE(swicp::io::readCalibTr(path("w/calib.txt")).isApprox(kittiTr(), 1e-12));
}

TEST_F(Poses, CalibWithoutTrOrWithShortTrIsAnError) {
  writeText(path("noTr.txt"), "P0: 1 0 0 0 0 1 0 0 0 0 1 0\n");
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readCalibTr(path("noTr.txt")); }),
              HasSubstr(path("noTr.txt").string() + ": no 'Tr:' line"));
  writeText(path("short.txt"), "P0: 1 0 0 0 0 1 0 0 0 0 1 0\nTr: 1 0 0 0 0 1 0 0 0 0 1\n");
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readCalibTr(path("short.txt")); }), HasSubstr(":2: Tr needs 12 numbers"));
}

TEST_F(Poses, TimesMustBeNonDecreasing) {
  swicp::io::writeTimes(path("times.txt"), {0.0, 0.1, 0.2});
  EXPECT_EQ(swicp::io::readTimes(path("times.txt")), (std::vector<double>{0.0, 0.1, 0.2}));
  writeText(path("back.txt"), "0.0\n0.2\n0.1\n");
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readTimes(path("back.txt")); }),
              HasSubstr(":3: timestamp goes backwards"));
}

TEST_F(Poses, LidarToCameraMapsForwardMotionToCameraZ) {
  // KITTI's Tr maps LiDAR x (forward) to camera z (forward): 1 m LiDAR-forward is ~1 m camera-forward.
  Trajectory lidar{Eigen::Isometry3d::Identity(), pose(0, 0, Eigen::Vector3d(1, 0, 0))};
  const Trajectory camera = swicp::io::lidarToCamera(lidar, kittiTr());
  EXPECT_TRUE(camera[0].isApprox(Eigen::Isometry3d::Identity(), 1e-12)) << "Tr I Tr^-1 = I";
  EXPECT_NEAR(camera[1].translation().z(), 1.0, 1e-3);
  EXPECT_NEAR(camera[1].translation().head<2>().norm(), 0.0, 1e-2);
}

TEST_F(Poses, FrameConversionRoundTrips) {
  const Trajectory lidar = sampleTrajectory();
  const Trajectory back = swicp::io::cameraToLidar(swicp::io::lidarToCamera(lidar, kittiTr()), kittiTr());
  for (std::size_t i = 0; i < lidar.size(); ++i) EXPECT_TRUE(back[i].isApprox(lidar[i], 1e-9)) << i;
}

}  // namespace
