// The `auto` sizes (scan_scale.hpp): car sizes for a car-size scan, finer ones for a small scene or a
// sparse scan, explicit values untouched.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "swicp/odometry/scan_scale.hpp"

namespace {

using swicp::ScanPoint;
using swicp::odometry::chooseScanScale;
using swicp::odometry::Cloud;
using swicp::odometry::OdometrySettings;

/// Points on a horizontal ring of radius `radius` at heights 0..`height`, `per_ring` around and
/// `rings` high: a cylinder of returns around the sensor, every point at about that range.
void addCylinder(Cloud& cloud, double radius, double height, int per_ring, int rings) {
  for (int k = 0; k < rings; ++k) {
    for (int i = 0; i < per_ring; ++i) {
      const double a = 2.0 * std::numbers::pi * i / per_ring;
      ScanPoint p;
      p.x = static_cast<float>(radius * std::cos(a));
      p.y = static_cast<float>(radius * std::sin(a));
      p.z = static_cast<float>(height * k / std::max(1, rings - 1));
      cloud.push_back(p);
    }
  }
}

TEST(ScanScale, CarSizeScanKeepsTheCarSizes) {
  Cloud scan;
  for (const double r : {10.0, 20.0, 30.0, 40.0, 60.0}) addCylinder(scan, r, 6.0, 2000, 8);
  const auto scale = chooseScanScale(scan, OdometrySettings{});
  EXPECT_GE(scale.range_p90, 40.0);
  EXPECT_DOUBLE_EQ(scale.map_voxel, swicp::odometry::kCarMapVoxel);
  EXPECT_DOUBLE_EQ(scale.registration_voxel, swicp::odometry::kCarRegistrationVoxel);
  EXPECT_DOUBLE_EQ(scale.initial_threshold, swicp::odometry::kCarInitialThreshold);
  EXPECT_GE(scale.registration_points, 1200U);
}

TEST(ScanScale, SmallRoomGetsProportionallyFinerSizes) {
  Cloud scan;
  addCylinder(scan, 4.0, 2.5, 4000, 40);  // a 4 m room: p90 range ~4.4 m, s ~0.22
  const OdometrySettings settings;
  const auto scale = chooseScanScale(scan, settings);
  const double s = scale.range_p90 / settings.auto_reference_range;
  EXPECT_LT(s, 0.3);
  EXPECT_NEAR(scale.initial_threshold, swicp::odometry::kCarInitialThreshold * s, 1e-9);
  EXPECT_LE(scale.registration_voxel, swicp::odometry::kCarRegistrationVoxel * s + 1e-9);
  EXPECT_LE(scale.map_voxel, scale.registration_voxel);
  EXPECT_GE(scale.registration_points, static_cast<std::size_t>(settings.auto_min_points));
}

TEST(ScanScale, SparseCarScanShrinksUntilEnoughPointsRemain) {
  Cloud scan;
  addCylinder(scan, 30.0, 4.0, 600, 6);  // 3,600 returns at 30 m: a sparse keyframe
  const OdometrySettings settings;
  const auto scale = chooseScanScale(scan, settings);
  EXPECT_LT(scale.registration_voxel, swicp::odometry::kCarRegistrationVoxel);
  EXPECT_GE(scale.registration_points, static_cast<std::size_t>(settings.auto_min_points));
  EXPECT_DOUBLE_EQ(scale.initial_threshold, swicp::odometry::kCarInitialThreshold);  // the scene is car-size
}

TEST(ScanScale, ExplicitSizesAreKeptAsGiven) {
  Cloud scan;
  addCylinder(scan, 4.0, 2.5, 300, 4);
  OdometrySettings settings;
  settings.map_voxel_size = 0.5;
  settings.registration_voxel_size = 1.0;
  settings.initial_threshold = 3.0;
  const auto scale = chooseScanScale(scan, settings);
  EXPECT_DOUBLE_EQ(scale.map_voxel, 0.5);
  EXPECT_DOUBLE_EQ(scale.registration_voxel, 1.0);
  EXPECT_DOUBLE_EQ(scale.initial_threshold, 3.0);
}

TEST(ScanScale, EmptyScanFallsBackToTheCarSizes) {
  const auto scale = chooseScanScale(Cloud{}, OdometrySettings{});
  EXPECT_EQ(scale.range_p90, 0.0);
  EXPECT_DOUBLE_EQ(scale.registration_voxel, swicp::odometry::kCarRegistrationVoxel);
  EXPECT_EQ(scale.registration_points, 0U);
}

using swicp::odometry::DensityController;
using swicp::odometry::ScanScale;

/// Feeds `count` registrations of predicted sigma `sigma` (m); returns how many changed the sizes.
int feed(DensityController& controller, ScanScale& scale, double sigma, std::size_t count) {
  int changes = 0;
  for (std::size_t k = 0; k < count; ++k) changes += controller.observe(sigma, scale) ? 1 : 0;
  return changes;
}

constexpr std::size_t kWindow = DensityController::kWindow;

TEST(DensityController, StepsFinerWhileSigmaIsAboveTheTargetAtMostTwice) {
  const ScanScale first;  // the car sizes, 0.8 / 1.5 m
  ScanScale scale = first;
  OdometrySettings settings;
  settings.target_precision = 0.008;
  DensityController controller(first, settings);
  EXPECT_EQ(feed(controller, scale, 0.02, kWindow), 0) << "the first window is a warm-up";
  EXPECT_EQ(feed(controller, scale, 0.02, kWindow - 1), 0) << "a decision needs a full window";
  EXPECT_EQ(feed(controller, scale, 0.02, 1), 1);
  EXPECT_NEAR(scale.registration_voxel, 1.5 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(scale.map_voxel / scale.registration_voxel, 0.8 / 1.5, 1e-12) << "the map voxel follows";
  EXPECT_EQ(feed(controller, scale, 0.02, 10 * kWindow), 1) << "capped at kMaxFinerSteps";
  EXPECT_NEAR(scale.registration_voxel, 0.75, 1e-12);
  // Between half the target and the target nothing moves; below half it steps back to the first sizes.
  EXPECT_EQ(feed(controller, scale, 0.005, 4 * kWindow), 0);
  EXPECT_EQ(feed(controller, scale, 0.003, 10 * kWindow), 2);
  EXPECT_DOUBLE_EQ(scale.registration_voxel, first.registration_voxel);
  EXPECT_DOUBLE_EQ(scale.map_voxel, first.map_voxel);
}

TEST(DensityController, DecidesOnTheMedianSoOneBadFrameDoesNotRefine) {
  const ScanScale first;
  ScanScale scale = first;
  DensityController controller(first, OdometrySettings{});
  feed(controller, scale, 0.004, kWindow);  // warm-up
  const double window[] = {0.004, std::numeric_limits<double>::infinity(), 0.05, 0.004, 0.005};
  int changes = 0;
  for (const double sigma : window) changes += controller.observe(sigma, scale) ? 1 : 0;
  EXPECT_EQ(changes, 0);
  EXPECT_DOUBLE_EQ(scale.registration_voxel, first.registration_voxel);
}

TEST(DensityController, ExplicitRegistrationVoxelOrZeroTargetKeepsTheSizes) {
  const ScanScale first;
  OdometrySettings explicit_voxel;
  explicit_voxel.registration_voxel_size = 1.5;
  OdometrySettings off;
  off.target_precision = 0.0;
  for (const auto& settings : {explicit_voxel, off}) {
    ScanScale scale = first;
    DensityController controller(first, settings);
    EXPECT_EQ(feed(controller, scale, 1.0, 10 * kWindow), 0);
    EXPECT_DOUBLE_EQ(scale.registration_voxel, first.registration_voxel);
  }
}

TEST(DensityController, RestartIgnoresAWindowAgain) {
  const ScanScale first;
  ScanScale scale = first;
  DensityController controller(first, OdometrySettings{});
  feed(controller, scale, 0.004, kWindow + 2);
  controller.restart();  // a map reset: the partial window and the next kWindow registrations do not count
  EXPECT_EQ(feed(controller, scale, 0.05, kWindow), 0);
  EXPECT_EQ(feed(controller, scale, 0.05, kWindow), 1);
}

}  // namespace
