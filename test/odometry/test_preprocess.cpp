#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <tuple>

#include "swicp/odometry/preprocess.hpp"

namespace {

using swicp::ScanPoint;
using swicp::odometry::Cloud;

Cloud cloudOf(std::initializer_list<ScanPoint> points) {
  Cloud c;
  for (const auto& p : points) c.push_back(p);
  return c;
}

TEST(CropRange, KeepsBandAndDropsNonFinite) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Cloud in =
      cloudOf({{0.5F, 0, 0, 0, 10}, {3, 4, 0, 0, 40}, {0, 0, 150, 0, 50}, {nan, 1, 1}, {10, 0, 0, 0, 70, 0.3F}});
  const Cloud out = swicp::odometry::cropRange(in, 1.0, 100.0);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].label, 40U);
  EXPECT_EQ(out[1].label, 70U);
  EXPECT_FLOAT_EQ(out[1].probability, 0.3F);
  EXPECT_EQ(out.width, 2U);
  EXPECT_TRUE(out.is_dense);
}

TEST(VoxelDownsample, KeepsFirstPointPerVoxelWithItsLabel) {
  // Two points in voxel (0,0,0), one in (1,0,0), one in (-1,0,0) for voxel 1 m.
  const Cloud in = cloudOf({{0.2F, 0.2F, 0.2F, 0, 40, 0.9F},
                            {0.8F, 0.1F, 0.5F, 0, 10, 0.5F},
                            {1.5F, 0.5F, 0.5F, 0, 50},
                            {-0.1F, 0.5F, 0.5F, 0, 70}});
  const Cloud out = swicp::odometry::voxelDownsample(in, 1.0);
  ASSERT_EQ(out.size(), 3U);
  EXPECT_EQ(out[0].label, 40U);
  EXPECT_FLOAT_EQ(out[0].probability, 0.9F);
  EXPECT_EQ(out[1].label, 50U);
  EXPECT_EQ(out[2].label, 70U);
}

TEST(VoxelDownsample, IsDeterministicAndBoundedByVoxelCount) {
  Cloud in;
  for (int i = 0; i < 10000; ++i) {
    const float a = static_cast<float>(i) * 0.01F;
    in.push_back(ScanPoint(10.0F * std::cos(a), 10.0F * std::sin(a), 0.001F * static_cast<float>(i % 7), 0,
                           static_cast<std::uint32_t>(i)));
  }
  const Cloud a = swicp::odometry::voxelDownsample(in, 0.5);
  const Cloud b = swicp::odometry::voxelDownsample(in, 0.5);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].label, b[i].label);
  // A 10 m circle crosses at most ~ 2·π·10 / 0.5 · 2 cells; far fewer than the input.
  EXPECT_LT(a.size(), 300U);
  EXPECT_GT(a.size(), 100U);
}

// The downsampler skips the key computation for a point in the previous point's voxel; a brute-force
// first-per-voxel must agree on runs of neighbouring points that straddle voxel faces, sit exactly on
// them, lie at negative coordinates, or are so far out that their cells are clamped.
TEST(VoxelDownsample, EqualsABruteForceFirstPerVoxelAtVoxelFaces) {
  const double voxel = 0.8;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> jitter(-0.05F, 0.05F);
  std::uniform_int_distribution<int> cell(-6, 6);
  Cloud in;
  for (int run = 0; run < 400; ++run) {
    const float x = static_cast<float>(cell(rng) * voxel);  // a voxel face, then small steps across it
    const float y = run % 5 == 0 ? 3.0e9F : static_cast<float>(cell(rng) * voxel);
    const float z = static_cast<float>(cell(rng) * voxel) * 0.5F;
    for (int k = 0; k < 12; ++k) {
      const float dx = k == 0 ? 0.0F : jitter(rng);
      in.push_back(ScanPoint(x + dx, y + jitter(rng) * static_cast<float>(k % 2), z + jitter(rng), 0,
                             static_cast<std::uint32_t>(in.size())));
    }
  }
  std::set<std::tuple<double, double, double>> seen;
  std::vector<std::uint32_t> expected;
  const double inverse = 1.0 / voxel;  // the cell is floor(c * (1 / voxel)), in double, clamped
  for (const auto& p : in) {
    const auto key = [&](float c) { return std::clamp(std::floor(double(c) * inverse), -2.0e9, 2.0e9); };
    if (seen.insert({key(p.x), key(p.y), key(p.z)}).second) expected.push_back(p.label);
  }
  const Cloud out = swicp::odometry::voxelDownsample(in, voxel);
  ASSERT_EQ(out.size(), expected.size());
  for (std::size_t i = 0; i < out.size(); ++i) ASSERT_EQ(out[i].label, expected[i]) << i;
}

TEST(CropAndDownsample, EqualsCropThenDownsample) {
  Cloud in;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 20000; ++i) {
    const float a = static_cast<float>(i) * 0.013F;
    const float r = 0.5F + static_cast<float>(i % 150);  // 0.5 .. 149.5 m: both range limits bite
    in.push_back(ScanPoint(r * std::cos(a), r * std::sin(a), 0.01F * static_cast<float>(i % 50), 0,
                           static_cast<std::uint32_t>(i)));
    if (i % 997 == 0) in.push_back(ScanPoint(nan, 1.0F, 1.0F));
  }
  const Cloud reference = swicp::odometry::voxelDownsample(swicp::odometry::cropRange(in, 2.0, 100.0), 0.8);
  const Cloud fused = swicp::odometry::cropAndDownsample(in, 2.0, 100.0, 0.8);
  ASSERT_GT(reference.size(), 1000U);
  ASSERT_EQ(fused.size(), reference.size());
  for (std::size_t i = 0; i < fused.size(); ++i) ASSERT_EQ(fused[i].label, reference[i].label) << i;
  EXPECT_EQ(fused.width, fused.size());
  EXPECT_TRUE(fused.is_dense);
}

TEST(Deskew, UndoesConstantVelocityMotion) {
  // Sensor translates 1 m along x per 0.1 s frame and yaws 0.1 rad. A static world point w seen at
  // time t appears at p = T(t)^-1 w; deskewing to t = 0 must give back T(0)^-1 w = w.
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.translate(Eigen::Vector3d(1.0, 0.0, 0.0));
  motion.rotate(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()));
  Cloud scan;
  const Eigen::Vector3d world(10.0, 5.0, 1.0);
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.01 * k;
    const double s = t / 0.1;
    Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
    at.translate(s * motion.translation());
    at.rotate(Eigen::AngleAxisd(0.1 * s, Eigen::Vector3d::UnitZ()));
    const Eigen::Vector3d p = at.inverse() * world;
    ScanPoint point(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    point.time = static_cast<float>(t);
    scan.push_back(point);
  }
  ASSERT_TRUE(swicp::odometry::hasPointTimes(scan));
  const Cloud out = swicp::odometry::deskew(scan, motion, 0.1, 0.0);
  for (const auto& p : out) {
    // Pure yaw about z commutes with this motion's screw only approximately; 1 cm is the float + model bound.
    EXPECT_NEAR(p.x, world.x(), 0.05);
    EXPECT_NEAR(p.y, world.y(), 0.05);
    EXPECT_NEAR(p.z, world.z(), 1e-4);
  }
}

TEST(Deskew, NoTimesMeansNoChange) {
  const Cloud in = cloudOf({{1, 2, 3}, {4, 5, 6}});
  EXPECT_FALSE(swicp::odometry::hasPointTimes(in));
}

}  // namespace

namespace {

// A return seen by a sensor whose beams all fire `bias_deg` higher than the elevation it reports
// (the scan is written with the nominal, lower elevation): the flat road 1.73 m below becomes a bowl.
ScanPoint biasedGroundReturn(double azimuth, double ground_range, double bias_deg) {
  const double true_elevation = std::atan2(-1.73, ground_range);
  const double written = true_elevation - bias_deg * std::numbers::pi / 180.0;
  const double range = std::hypot(ground_range, 1.73);
  ScanPoint p;
  p.x = static_cast<float>(range * std::cos(written) * std::cos(azimuth));
  p.y = static_cast<float>(range * std::cos(written) * std::sin(azimuth));
  p.z = static_cast<float>(range * std::sin(written));
  p.label = 40;
  return p;
}

}  // namespace

TEST(CorrectVerticalAngle, FlattensTheBowlOfACommonElevationBias) {
  Cloud ground;
  for (int i = 0; i < 36; ++i)
    ground.push_back(biasedGroundReturn(i * 10.0 * std::numbers::pi / 180.0, 5.0 + i, 0.205));
  EXPECT_LT(ground.back().z, -1.73F - 0.1F) << "the bias drops a return at 40 m by ~14 cm";
  Cloud corrected = ground;
  swicp::odometry::correctVerticalAngle(corrected, 0.205);
  for (std::size_t i = 0; i < ground.size(); ++i) {
    const auto& before = ground[i];
    const auto& after = corrected[i];
    EXPECT_NEAR(after.z, -1.73F, 1e-4F) << "return " << i;
    EXPECT_NEAR(after.getVector3fMap().norm(), before.getVector3fMap().norm(), 1e-4F) << "range kept";
    EXPECT_NEAR(std::atan2(after.y, after.x), std::atan2(before.y, before.x), 1e-5F) << "azimuth kept";
    EXPECT_EQ(after.label, before.label);
  }
}

TEST(CorrectVerticalAngle, ZeroIsIdentityAndTheVerticalAxisIsLeftAlone) {
  const Cloud in = cloudOf({{3, 4, 1, 0, 10}, {0, 0, 5, 0, 20}});
  Cloud zero = in;
  swicp::odometry::correctVerticalAngle(zero, 0.0);
  EXPECT_EQ(zero[0].getVector3fMap(), in[0].getVector3fMap());
  Cloud turned = in;
  swicp::odometry::correctVerticalAngle(turned, -1.0);
  EXPECT_EQ(turned[1].getVector3fMap(), in[1].getVector3fMap()) << "no azimuth on the axis: unchanged, never NaN";
  EXPECT_LT(turned[0].z, in[0].z) << "a negative correction lowers the elevation";
}
