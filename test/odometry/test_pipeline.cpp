#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <numbers>

#include "swicp/odometry/pipeline.hpp"
#include "synthetic_scene.hpp"

namespace {

using swicp::odometry::FallbackReason;
using swicp::odometry::FrameResult;
using swicp::odometry::OdometryConfig;
using swicp::odometry::OdometryPipeline;
using swicp::test::drivePose;

OdometryConfig testConfig() {
  OdometryConfig c;
  c.odometry.max_range = 40.0;
  c.odometry.map_voxel_size = 0.4;
  c.odometry.registration_voxel_size = 0.8;
  return c;
}

double translationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

struct DriveResult {
  std::vector<FrameResult> frames;
};

/// Runs `count` frames of `scene` along drivePose; `scan_of` may replace a frame's scan.
template <typename ScanOf>
DriveResult drive(OdometryPipeline& pipeline, std::size_t count, ScanOf scan_of) {
  pipeline.setInitialPose(drivePose(0));
  DriveResult run;
  for (std::size_t i = 0; i < count; ++i) run.frames.push_back(pipeline.process(scan_of(i), i));
  return run;
}

DriveResult driveStreet(OdometryPipeline& pipeline, std::size_t count) {
  const auto scene = swicp::test::street();
  return drive(pipeline, count,
               [&](std::size_t i) { return scene.scan(drivePose(i), 100 + static_cast<std::uint32_t>(i)); });
}

TEST(OdometryPipeline, TracksAStreetWithinCentimetres) {
  OdometryPipeline pipeline(testConfig(), std::nullopt);
  const DriveResult run = driveStreet(pipeline, 25);
  for (const auto& frame : run.frames) {
    EXPECT_FALSE(frame.fallback) << "frame " << frame.frame << " " << swicp::odometry::fallbackReasonName(frame.reason)
                                 << " " << frame.detail;
    // Points are fresh random samples of the surfaces (6 / m²) thinned to 0.8 m voxels: the
    // per-frame alignment noise is a few mm, and 25 frames of it stay below 5 cm.
    EXPECT_LT(translationError(frame.pose, drivePose(frame.frame)), 0.05) << "frame " << frame.frame;
  }
  EXPECT_GT(run.frames.back().correspondences, 100U);
}

TEST(OdometryPipeline, EmptyAndTinyScansFallBackAndAreFlagged) {
  OdometryPipeline pipeline(testConfig(), std::nullopt);
  const auto scene = swicp::test::street();
  const DriveResult run = drive(pipeline, 14, [&](std::size_t i) {
    auto scan = scene.scan(drivePose(i), 7 + static_cast<std::uint32_t>(i));
    if (i == 6) scan.clear();
    if (i == 7) scan.resize(10);
    return scan;
  });
  for (std::size_t i : {6U, 7U}) {
    EXPECT_TRUE(run.frames[i].fallback);
    EXPECT_EQ(run.frames[i].reason, FallbackReason::too_few_points);
    EXPECT_TRUE(run.frames[i].pose.matrix().allFinite());
    // Constant velocity over two frames of a 1 m/frame, gently turning drive: within 15 cm.
    EXPECT_LT(translationError(run.frames[i].pose, drivePose(i)), 0.15);
  }
  EXPECT_FALSE(run.frames[8].fallback);
  EXPECT_LT(translationError(run.frames.back().pose, drivePose(13)), 0.05);
}

TEST(OdometryPipeline, NonFinitePointsAreDroppedNeverPropagated) {
  OdometryPipeline pipeline(testConfig(), std::nullopt);
  const auto scene = swicp::test::street();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const DriveResult run = drive(pipeline, 6, [&](std::size_t i) {
    auto scan = scene.scan(drivePose(i), 3 + static_cast<std::uint32_t>(i));
    for (std::size_t k = 0; k < scan.size(); k += 10) scan[k].x = nan;
    scan[1].y = std::numeric_limits<float>::infinity();
    return scan;
  });
  for (const auto& frame : run.frames) {
    EXPECT_FALSE(frame.fallback);
    EXPECT_LT(translationError(frame.pose, drivePose(frame.frame)), 0.05);
  }
}

TEST(OdometryPipeline, FeaturelessPlaneIsFlaggedDegenerateAndKeepsThePrediction) {
  OdometryPipeline pipeline(testConfig(), std::nullopt);
  const auto flat = swicp::test::plane();
  const auto street = swicp::test::street();
  // 6 frames of street (the velocity is learnt), 6 of a bare plane, then the street again.
  const DriveResult run = drive(pipeline, 20, [&](std::size_t i) {
    return (i >= 6 && i < 12 ? flat : street).scan(drivePose(i), 50 + static_cast<std::uint32_t>(i));
  });
  for (std::size_t i = 7; i < 12; ++i) {
    EXPECT_TRUE(run.frames[i].degenerate)
        << "frame " << i << " " << swicp::odometry::fallbackReasonName(run.frames[i].reason) << " "
        << run.frames[i].detail << " corr " << run.frames[i].correspondences;
    EXPECT_TRUE(run.frames[i].pose.matrix().allFinite());
    // x, y and yaw are held at the constant-velocity prediction: the drive's velocity changes slowly,
    // so the error after 5 frames stays below 30 cm.
    EXPECT_LT(translationError(run.frames[i].pose, drivePose(i)), 0.3) << "frame " << i;
  }
  // Back in the street: not degenerate any more, and re-registered onto the street map.
  EXPECT_FALSE(run.frames[19].degenerate);
  EXPECT_FALSE(run.frames[19].fallback);
}

TEST(OdometryPipeline, CorridorIsFlaggedDegenerateAndFallbackOptionTakesThePrediction) {
  OdometryConfig config = testConfig();
  config.odometry.degenerate_fallback = true;
  OdometryPipeline pipeline(config, std::nullopt);
  const auto scene = swicp::test::corridor();
  const DriveResult run = drive(pipeline, 8, [&](std::size_t i) {
    return scene.scan(drivePose(i, 1.0, 0.0), 70 + static_cast<std::uint32_t>(i));
  });
  std::size_t flagged = 0;
  for (std::size_t i = 1; i < run.frames.size(); ++i) {
    const auto& frame = run.frames[i];
    if (frame.degenerate) {
      ++flagged;
      EXPECT_TRUE(frame.fallback);
      EXPECT_EQ(frame.reason, FallbackReason::degenerate);
    }
    EXPECT_TRUE(frame.pose.matrix().allFinite());
    std::cout << "corridor frame " << i << " degenerate " << frame.degenerate << " reason "
              << swicp::odometry::fallbackReasonName(frame.reason) << " " << frame.detail << " corr "
              << frame.correspondences << " used " << frame.points_used << " ratio " << frame.eigen_ratio << "\n";
  }
  EXPECT_GE(flagged, run.frames.size() - 2) << "the corridor axis is unobservable in every frame";
}

TEST(OdometryPipeline, AllWeightsZeroFallsBack) {
  OdometryPipeline pipeline(testConfig(), std::nullopt);
  const auto scene = swicp::test::street();
  pipeline.setInitialPose(drivePose(0));
  for (std::size_t i = 0; i < 5; ++i)
    (void)pipeline.process(scene.scan(drivePose(i), static_cast<std::uint32_t>(i)), i);
  pipeline.setWeightFunction([](const swicp_weight_batch& batch, float* weights, std::string&) {
    std::fill(weights, weights + batch.count, 0.0F);
    return true;
  });
  const FrameResult zero = pipeline.process(scene.scan(drivePose(5), 5), 5);
  EXPECT_TRUE(zero.fallback);
  EXPECT_EQ(zero.reason, FallbackReason::too_few_correspondences);
  EXPECT_EQ(zero.correspondences, 0U);
  EXPECT_LT(translationError(zero.pose, drivePose(5)), 0.1);
  pipeline.setWeightFunction({});
  const FrameResult next = pipeline.process(scene.scan(drivePose(6), 6), 6);
  EXPECT_FALSE(next.fallback);
  EXPECT_LT(translationError(next.pose, drivePose(6)), 0.05);
}

TEST(OdometryPipeline, WeightErrorFallsBack) {
  OdometryPipeline pipeline(testConfig(), std::nullopt);
  const auto scene = swicp::test::street();
  pipeline.setInitialPose(drivePose(0));
  for (std::size_t i = 0; i < 3; ++i)
    (void)pipeline.process(scene.scan(drivePose(i), static_cast<std::uint32_t>(i)), i);
  pipeline.setWeightFunction([](const swicp_weight_batch&, float*, std::string& error) {
    error = "plugin exploded";
    return false;
  });
  const FrameResult failed = pipeline.process(scene.scan(drivePose(3), 3), 3);
  EXPECT_TRUE(failed.fallback);
  EXPECT_EQ(failed.reason, FallbackReason::weight_error);
}

TEST(OdometryPipeline, ScanFromADifferentPlaceIsRejectedAndTrackingRecovers) {
  OdometryPipeline pipeline(testConfig(), std::nullopt);
  const auto scene = swicp::test::street();
  // Frame 8 is seen from 60 m further down the street and turned by 90°: a wrong-place scan.
  Eigen::Isometry3d elsewhere = drivePose(68);
  elsewhere.rotate(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  const DriveResult run = drive(pipeline, 14, [&](std::size_t i) {
    return scene.scan(i == 8 ? elsewhere : drivePose(i), 300 + static_cast<std::uint32_t>(i));
  });
  const auto& jump = run.frames[8];
  EXPECT_TRUE(jump.fallback);
  EXPECT_TRUE(jump.reason == FallbackReason::implausible_update || jump.reason == FallbackReason::low_inlier_ratio ||
              jump.reason == FallbackReason::too_few_correspondences ||
              jump.reason == FallbackReason::unlike_recent_frames)
      << swicp::odometry::fallbackReasonName(jump.reason);
  EXPECT_LT(translationError(jump.pose, drivePose(8)), 0.1);  // the prediction
  for (std::size_t i = 9; i < 14; ++i) {
    EXPECT_FALSE(run.frames[i].fallback) << "frame " << i;
    EXPECT_LT(translationError(run.frames[i].pose, drivePose(i)), 0.05) << "frame " << i;
  }
}

/// The drive, 4 m further along from frame 8 on.
Eigen::Isometry3d jumpedDrivePose(std::size_t i) {
  Eigen::Isometry3d p = drivePose(i);
  if (i >= 8) p.translation().x() += 4.0;
  return p;
}

DriveResult driveJumped(OdometryPipeline& pipeline, std::size_t count) {
  const auto scene = swicp::test::street();
  return drive(pipeline, count,
               [&](std::size_t i) { return scene.scan(jumpedDrivePose(i), 500 + static_cast<std::uint32_t>(i)); });
}

// From frame 8 on the sensor is 4 m further along than constant velocity predicts (a dropped stretch
// of data, a keyframe gap). The scan still overlaps the map and registers well, so it must be followed,
// not rejected for its size (a hand-held turn or a sparse keyframe stream looks just like this).
TEST(OdometryPipeline, SuddenJumpThatTheScanSupportsIsFollowed) {
  OdometryPipeline pipeline(testConfig(), std::nullopt);
  const DriveResult run = driveJumped(pipeline, 12);
  for (std::size_t i = 8; i < 12; ++i) {
    EXPECT_FALSE(run.frames[i].fallback) << "frame " << i << " "
                                         << swicp::odometry::fallbackReasonName(run.frames[i].reason);
    EXPECT_LT(translationError(run.frames[i].pose, jumpedDrivePose(i)), 0.05) << "frame " << i;
  }
}

// Fewer iterations than the 4 m jump takes from the prediction (27), more than half of them.
constexpr int kCappedIterations = 15;

// The same jump with an iteration cap too low to reach it in one run: the run that hits the cap goes on
// from where it stopped (iterations counts both runs) and is accepted as ICP's own result, without the
// hypothesis search that used to follow every capped run.
TEST(OdometryPipeline, ARunThatHitsTheIterationCapContinuesFromWhereItStopped) {
  OdometryConfig config = testConfig();
  config.registration.max_iterations = kCappedIterations;
  OdometryPipeline pipeline(config, std::nullopt);
  const DriveResult run = driveJumped(pipeline, 9);
  const FrameResult& jumped = run.frames[8];
  EXPECT_FALSE(jumped.fallback) << swicp::odometry::fallbackReasonName(jumped.reason);
  EXPECT_GT(jumped.iterations, kCappedIterations);
  EXPECT_LE(jumped.iterations, 2 * kCappedIterations);
  EXPECT_FALSE(jumped.recovered);
  EXPECT_EQ(jumped.hypothesis, "prediction");
  EXPECT_LT(translationError(jumped.pose, jumpedDrivePose(8)), 0.05);
}

// The old car-like bound is still available on request, and then rejects the same jump.
TEST(OdometryPipeline, ExplicitCorrectionBoundRejectsTheJump) {
  OdometryConfig config = testConfig();
  config.odometry.max_correction_translation = 1.5;
  OdometryPipeline pipeline(config, std::nullopt);
  const DriveResult run = driveJumped(pipeline, 9);
  EXPECT_TRUE(run.frames[8].fallback);
  EXPECT_EQ(run.frames[8].reason, FallbackReason::implausible_update);
  EXPECT_TRUE(run.frames[8].pose.matrix().allFinite());
}

// A hand-held turn that constant velocity misses: after a steady drive the sensor is suddenly yawed by
// 40° more than predicted. The recovery search must find it and say so in the frame's diagnostics.
TEST(OdometryPipeline, RecoverySearchFindsAnUnpredictedTurn) {
  OdometryPipeline pipeline(testConfig(), std::nullopt);
  const auto scene = swicp::test::street();
  const double turn = 40.0 * std::numbers::pi / 180.0;
  const auto truth = [&](std::size_t i) {
    Eigen::Isometry3d p = drivePose(i);
    if (i >= 8) p.rotate(Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()));
    return p;
  };
  const DriveResult run =
      drive(pipeline, 11, [&](std::size_t i) { return scene.scan(truth(i), 700 + static_cast<std::uint32_t>(i)); });
  const FrameResult& turned = run.frames[8];
  EXPECT_FALSE(turned.fallback) << swicp::odometry::fallbackReasonName(turned.reason);
  EXPECT_TRUE(turned.recovered);
  EXPECT_NE(turned.hypothesis, "prediction");
  for (std::size_t i = 8; i < 11; ++i) {
    EXPECT_LT(translationError(run.frames[i].pose, truth(i)), 0.05) << "frame " << i;
    const Eigen::AngleAxisd error((run.frames[i].pose.inverse() * truth(i)).rotation());
    EXPECT_LT(error.angle(), 0.2 * std::numbers::pi / 180.0) << "frame " << i;
  }
}

// A head turning back: frame 7 is yawed 40° (the velocity takes the turn on, so frame 8 is predicted at
// 80°), frame 8 is back at -20°, 100° from the prediction and beyond every rotation about it (the test
// fails without the turns about the last pose; 60° from it finds it).
TEST(OdometryPipeline, RecoverySearchFindsATurnThatReverses) {
  OdometryPipeline pipeline(testConfig(), std::nullopt);
  const auto scene = swicp::test::street();
  const auto yaw = [](std::size_t i) { return (i == 7 ? 40.0 : i >= 8 ? -20.0 : 0.0) * std::numbers::pi / 180.0; };
  const auto truth = [&](std::size_t i) {
    Eigen::Isometry3d p = drivePose(i);
    p.rotate(Eigen::AngleAxisd(yaw(i), Eigen::Vector3d::UnitZ()));
    return p;
  };
  const DriveResult run =
      drive(pipeline, 10, [&](std::size_t i) { return scene.scan(truth(i), 900 + static_cast<std::uint32_t>(i)); });
  const FrameResult& reversed = run.frames[8];
  EXPECT_FALSE(reversed.fallback) << swicp::odometry::fallbackReasonName(reversed.reason);
  EXPECT_TRUE(reversed.recovered);
  for (std::size_t i = 7; i < 10; ++i) {
    EXPECT_LT(translationError(run.frames[i].pose, truth(i)), 0.05) << "frame " << i;
    const Eigen::AngleAxisd error((run.frames[i].pose.inverse() * truth(i)).rotation());
    EXPECT_LT(error.angle(), 0.2 * std::numbers::pi / 180.0) << "frame " << i;
  }
}

// Starting at 25 m/s with the velocity unknown, on a highway whose forward direction only a few posts
// pin: from the standing-still prediction ICP settles on part of the motion, and the map then keeps
// the error. The startup search also tries forward offsets and keeps the best-overlapping solution.
TEST(OdometryPipeline, StartupSearchFindsTheMotionOfAVehicleAlreadyAtSpeed) {
  const auto scene = swicp::test::highway();
  const auto run = [&](double startup_max_speed) {
    OdometryConfig config = testConfig();
    config.odometry.startup_max_speed = startup_max_speed;
    OdometryPipeline pipeline(config, std::nullopt);
    pipeline.setInitialPose(drivePose(0, 2.5, 0.0));
    std::vector<FrameResult> frames;
    for (std::size_t i = 0; i < 8; ++i)
      frames.push_back(pipeline.process(scene.scan(drivePose(i, 2.5, 0.0), 300 + static_cast<std::uint32_t>(i)), i));
    return frames;
  };
  const auto searched = run(30.0);
  for (const auto& frame : searched) {
    EXPECT_FALSE(frame.fallback) << "frame " << frame.frame;
    EXPECT_LT(translationError(frame.pose, drivePose(frame.frame, 2.5, 0.0)), 0.1) << "frame " << frame.frame;
  }
  // Control: without the search the same drive loses most of the first step.
  const auto standing = run(0.0);
  EXPECT_GT(translationError(standing[1].pose, drivePose(1, 2.5, 0.0)), 0.5);
}

TEST(OdometryPipeline, BitIdenticalAcrossThreadCountsAndRuns) {
  const auto poses = [](unsigned threads) {
    OdometryPipeline pipeline(testConfig(), std::nullopt, threads);
    const DriveResult run = driveStreet(pipeline, 10);
    std::vector<Eigen::Matrix4d> out;
    for (const auto& f : run.frames) out.push_back(f.pose.matrix());
    return out;
  };
  const auto one = poses(1);
  const auto two = poses(2);
  const auto again = poses(1);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(std::memcmp(one[i].data(), two[i].data(), sizeof(double) * 16), 0) << "frame " << i;
    EXPECT_EQ(std::memcmp(one[i].data(), again[i].data(), sizeof(double) * 16), 0) << "frame " << i;
  }
}

}  // namespace
