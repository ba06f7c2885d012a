// The KITTI metric against hand-computed cases and the devkit's segment rules.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "swicp/core/error.hpp"
#include "swicp/eval/kitti_metric.hpp"
#include "swicp/io/poses.hpp"
#include "trajectories.hpp"
#include "shared_data.hpp"

namespace {

using swicp::eval::kPi;
using swicp::eval::Trajectory;
using swicp::test::integrate;
using swicp::test::yawStep;

// 0.5 m steps are exact in float32, so the devkit's float path lengths are exact: a segment of length
// L starts at frame f and ends at f + 2L + 1 (the first frame with d > d[f] + L), spanning L + 0.5 m.
constexpr double kStep = 0.5;
constexpr std::size_t kFrames = 1601;  // 800 m

std::size_t expectedSegments(double length) {
  // first frames f = 0, 10, ... with f + 2L + 1 <= kFrames - 1
  const double last_first = static_cast<double>(kFrames - 1) - (2.0 * length + 1.0);
  return last_first < 0 ? 0 : static_cast<std::size_t>(last_first / 10.0) + 1;
}

TEST(KittiMetric, SegmentCountsFollowTheDevkitRule) {
  const Trajectory gt = integrate(kFrames, yawStep(0, kStep));
  const auto metric = swicp::eval::evaluateKitti(gt, gt);
  std::size_t total = 0;
  ASSERT_EQ(metric.per_length.size(), 8U);
  for (const auto& row : metric.per_length) {
    EXPECT_EQ(row.segment_count, expectedSegments(row.length_m)) << row.length_m << " m";
    total += row.segment_count;
  }
  EXPECT_EQ(metric.per_length.back().segment_count, 0U) << "800 m needs more than the 800 m driven";
  EXPECT_EQ(metric.segment_count, total);
  for (const auto& s : metric.segments) EXPECT_EQ(s.last_frame - s.first_frame, 2 * s.length_m + 1);
}

TEST(KittiMetric, OnePercentTranslationDriftGivesOnePercent) {
  // Each estimated step is 1 % too long. Over a segment spanning L + 0.5 m the error is 0.01 (L + 0.5),
  // divided by L: 1 % · (1 + 0.5 / L), i.e. between 1.000625 % (L = 800) and 1.005 % (L = 100).
  const Trajectory gt = integrate(kFrames, yawStep(0, kStep));
  const Trajectory est = integrate(kFrames, yawStep(0, 1.01 * kStep));
  const auto metric = swicp::eval::evaluateKitti(gt, est);
  ASSERT_TRUE(metric.has_segments);
  double expected_sum = 0;
  for (const auto& row : metric.per_length) {
    if (row.segment_count == 0) continue;
    const double expected = 1.0 * (1.0 + 0.5 / row.length_m);
    EXPECT_NEAR(row.translation_percent, expected, 1e-5) << row.length_m;  // float32 per-segment errors
    EXPECT_NEAR(row.rotation_deg_per_100m, 0.0, 1e-9);
    expected_sum += expected * static_cast<double>(row.segment_count);
  }
  EXPECT_NEAR(metric.translation_percent, expected_sum / static_cast<double>(metric.segment_count), 1e-5)
      << "the average is segment-weighted, not a mean of the per-length rows";
  EXPECT_GT(metric.translation_percent, 1.0);
  EXPECT_LT(metric.translation_percent, 1.005);
}

TEST(KittiMetric, ConstantYawBiasGivesExpectedDegreesPer100m) {
  // Ground truth drives straight; the estimate turns by δ = 0.01° more per frame. A segment of length
  // L spans k = 2L + 1 frames, so E has rotation angle k·δ, and r_err = k·δ / L rad per m, i.e.
  // 100 · δ[°] · (2L + 1) / L  °/100 m = 2° · (1 + 1 / (2L)) /100 m for δ = 0.01°.
  // Tolerance: the devkit sums the trace in float32 (ulp 2.4e-7 near 3) and rounds d to float32, so
  // cos θ is off by up to ~1e-7 and θ by ~1e-7/θ ≤ 3e-6 rad at θ ≥ 0.035 rad (L = 100): < 1e-4 relative.
  const double delta_deg = 0.01;
  const Trajectory gt = integrate(kFrames, yawStep(0, kStep));
  const Trajectory est = integrate(kFrames, yawStep(delta_deg * kPi / 180.0, kStep));
  const auto metric = swicp::eval::evaluateKitti(gt, est);
  double expected_sum = 0;
  for (const auto& row : metric.per_length) {
    if (row.segment_count == 0) continue;
    const double expected = 100.0 * delta_deg * (2.0 * row.length_m + 1.0) / row.length_m;
    EXPECT_NEAR(row.rotation_deg_per_100m, expected, 1e-4 * expected) << row.length_m;
    expected_sum += expected * static_cast<double>(row.segment_count);
  }
  EXPECT_NEAR(metric.rotation_deg_per_100m, expected_sum / static_cast<double>(metric.segment_count), 2e-4);
}

TEST(KittiMetric, PiIsExactNot314) {
  // The estimate's heading turns by 0.5 rad in place at frame 201 (position unchanged). The first 100 m
  // segment (frames 0 -> 201) then has E = R(0.5)⁻¹: 0.5 rad over 100 m = 0.5 · 180/π = 28.6479 °/100 m,
  // while 180/3.14 would give 28.6624. The devkit's float32 acos is accurate to ~1e-7 rad here.
  const Trajectory gt = integrate(kFrames, yawStep(0, kStep));
  Trajectory est = gt;
  for (std::size_t i = 201; i < est.size(); ++i) est[i] = est[i] * yawStep(0.5, 0);
  const auto segments = swicp::eval::kittiSegments(gt, est);
  ASSERT_FALSE(segments.empty());
  const auto& first = segments.front();
  ASSERT_EQ(first.first_frame, 0U);
  ASSERT_EQ(first.last_frame, 201U);
  const auto metric = swicp::eval::summarizeKitti({first});
  EXPECT_NEAR(metric.rotation_deg_per_100m, 0.5 * 180.0 / kPi, 1e-4);
  EXPECT_GT(std::abs(metric.rotation_deg_per_100m - 0.5 * 180.0 / 3.14), 1e-2);
  EXPECT_NEAR(metric.translation_percent, 0.0, 1e-9);
}

TEST(KittiMetric, GroundTruthAgainstItselfIsZero) {
  const Trajectory gt = swicp::test::curvyDrive(3000, 0.9);
  const auto metric = swicp::eval::evaluateKitti(gt, gt);
  ASSERT_TRUE(metric.has_segments);
  EXPECT_LT(metric.translation_percent, 1e-10);
  EXPECT_EQ(metric.rotation_deg_per_100m, 0.0) << "float32 acos(1) is exactly 0, as in the devkit";
}

TEST(KittiMetric, EstimateInLidarFrameRoundTripsThroughTr) {
  Eigen::Isometry3d Tr = Eigen::Isometry3d::Identity();  // a KITTI-like LiDAR->camera axis swap plus offset
  Tr.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  Tr.translation() = Eigen::Vector3d(-0.01, -0.05, -0.29);
  const Trajectory gt = swicp::test::curvyDrive(1500, 0.9);
  const Trajectory est_lidar = swicp::io::cameraToLidar(gt, Tr);
  const auto converted = swicp::eval::evaluateKitti(gt, swicp::io::lidarToCamera(est_lidar, Tr));
  EXPECT_LT(converted.translation_percent, 1e-9);
  const auto unconverted = swicp::eval::evaluateKitti(gt, est_lidar);
  EXPECT_GT(unconverted.translation_percent, 50.0) << "forgetting the conversion must be visible";
}

TEST(KittiMetric, ShortRunHasNoSegmentsAndNoNaN) {
  const Trajectory gt = integrate(6, yawStep(0, 0.86));
  const auto metric = swicp::eval::evaluateKitti(gt, gt);
  EXPECT_FALSE(metric.has_segments);
  EXPECT_EQ(metric.segment_count, 0U);
  EXPECT_EQ(metric.translation_percent, 0.0);
  EXPECT_EQ(metric.per_length.size(), 8U);
  for (const auto& row : metric.per_length) EXPECT_EQ(row.segment_count, 0U);
}

TEST(KittiMetric, PoseCountMismatchThrows) {
  const Trajectory gt = integrate(30, yawStep(0, 1));
  const Trajectory est = integrate(29, yawStep(0, 1));
  EXPECT_THROW((void)swicp::eval::evaluateKitti(gt, est), swicp::Error);
}

TEST(KittiMetric, RealSequence00AgainstItselfHas3283Segments) {
  const std::filesystem::path file = swicp::test::kSharedData / "kitti_gt_poses/00.txt";
  SWICP_REQUIRE_PATH(file);
  const Trajectory gt = swicp::io::readKittiPoses(file);
  const auto metric = swicp::eval::evaluateKitti(gt, gt);
  EXPECT_EQ(metric.segment_count, 3283U);
  EXPECT_LT(metric.translation_percent, 1e-9);
  EXPECT_EQ(metric.rotation_deg_per_100m, 0.0);
}

}  // namespace
