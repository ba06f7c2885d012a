// The `auto` sizes (scan_scale.hpp): car sizes for a car-size scan, finer ones for a small scene or a
// sparse scan, explicit values untouched.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

}  // namespace
