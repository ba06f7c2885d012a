// Online elevation-bias calibration (issue #15): scan pairs on the simulated city, whose hdl64 carries
// KITTI's 0.205 degree common elevation bias (plus 0.03 degree per beam), against the ideal sensor.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "swicp/core/error.hpp"
#include "swicp/core/ini.hpp"
#include "swicp/odometry/config.hpp"
#include "swicp/odometry/elevation_calibration.hpp"
#include "swicp/odometry/pipeline.hpp"
#include "swicp/sim/simulator.hpp"

namespace {

using swicp::odometry::Cloud;
using swicp::odometry::ElevationCalibration;

constexpr double kDegree = M_PI / 180.0;
constexpr double kSimulatedBiasDeg = 0.205;  // sensor.cpp: hdl64's elevation_bias_deg

swicp::sim::Simulator citySimulator(bool ideal, std::size_t frames, std::uint64_t seed) {
  swicp::sim::SimOptions options;
  options.scenario = "urban";
  options.frames = frames;
  options.seed = seed;
  options.ideal_sensor = ideal;
  options.predicted_labels = false;
  return swicp::sim::Simulator(options);
}

/// The frame at least `baseline` metres (the default pair baseline) on from `first`.
std::size_t frameAfter(const swicp::sim::Simulator& sim, std::size_t first, double baseline) {
  std::size_t k = first + 1;
  while (k + 1 < sim.frames() &&
         (sim.lidarPose(first).translation() - sim.lidarPose(k).translation()).norm() < baseline) {
    ++k;
  }
  return k;
}

/// The correction (degrees) one pair of true-pose scans a baseline apart calls for, each scan already
/// corrected by the given degrees.
double pairCorrectionDeg(bool ideal, std::size_t first, double kept_deg = 0.0, double now_deg = 0.0) {
  const auto sim = citySimulator(ideal, first + 80, 7);
  const swicp::odometry::OdometryConfig config;
  const std::size_t second = frameAfter(sim, first, config.odometry.elevation_calibration_baseline);
  Cloud kept = swicp::odometry::cropAndDownsample(sim.groundTruthScan(first).cloud, 2.0, 100.0, 0.8);
  Cloud now = swicp::odometry::cropAndDownsample(sim.groundTruthScan(second).cloud, 2.0, 100.0, 1.5);
  swicp::odometry::correctVerticalAngle(kept, kept_deg);
  swicp::odometry::correctVerticalAngle(now, now_deg);
  swicp::map::VoxelMap key(swicp::odometry::keptScanMapConfig(config.map, 0.8));
  key.insert(kept, 0);
  const Eigen::Isometry3d truth = sim.lidarPose(first).inverse() * sim.lidarPose(second);
  const auto m = swicp::odometry::measureElevationPair(key, kept_deg * kDegree, now, now_deg * kDegree, truth, 1.6);
  EXPECT_TRUE(m.has_value());
  if (!m) return NAN;
  EXPECT_GT(m->correspondences, 500U);
  EXPECT_LT(std::sqrt(m->variance) / kDegree, 0.05);  // one pair already resolves a tenth of a degree
  return m->correction / kDegree;
}

TEST(ElevationCalibration, OnePairTellsTheBiasedSensorFromTheIdealOne) {
  // A single pair also reads the street (voxel centroids, normals of one sparse scan): pairs scatter by
  // ~0.05 degree about the truth (docs/results.md section 4), so each is checked against a 0.1 band.
  for (const std::size_t first : {20U, 40U, 60U}) {
    const double biased = pairCorrectionDeg(false, first);
    const double ideal = pairCorrectionDeg(true, first);
    EXPECT_NEAR(biased, kSimulatedBiasDeg, 0.1) << "frame " << first;
    EXPECT_NEAR(ideal, 0.0, 0.1) << "frame " << first;
  }
}

TEST(ElevationCalibration, AnAppliedCorrectionIsAccountedFor) {
  // Both scans already partly corrected, by different amounts: the answer is still the total correction.
  // Moved points meet other neighbours (0.2 degree is 35 cm at 100 m), so answers differ by ~0.015;
  // a sign error in the accounting would move them by the applied 0.05-0.2.
  const double raw = pairCorrectionDeg(false, 40);
  EXPECT_NEAR(pairCorrectionDeg(false, 40, 0.1, 0.05), raw, 0.03);
  EXPECT_NEAR(pairCorrectionDeg(false, 40, 0.2, 0.2), raw, 0.03);
}

swicp::odometry::FrameResult runCity(bool ideal, ElevationCalibration mode, std::size_t frames) {
  const auto sim = citySimulator(ideal, frames, 3);
  swicp::odometry::OdometryConfig config;
  config.odometry.elevation_calibration = mode;
  swicp::odometry::OdometryPipeline pipeline(config, std::nullopt);
  swicp::odometry::FrameResult last;
  for (std::size_t k = 0; k < frames; ++k) {
    last = pipeline.process(sim.scan(k).cloud, k);
    EXPECT_FALSE(last.fallback) << "frame " << k;
  }
  return last;
}

TEST(ElevationCalibration, AutoFindsAndAppliesTheSimulatedBias) {
  const auto last = runCity(false, ElevationCalibration::automatic, 200);
  EXPECT_GE(last.elevation.pairs, 10U);
  EXPECT_NEAR(last.elevation.estimate_deg, kSimulatedBiasDeg, 0.03);
  EXPECT_GT(last.elevation.sigma_deg, 0.0);
  EXPECT_LT(last.elevation.sigma_deg, 0.02);
  EXPECT_DOUBLE_EQ(last.elevation.applied_deg, last.elevation.estimate_deg);
}

TEST(ElevationCalibration, AutoOnTheIdealSensorStaysNearZero) {
  const auto last = runCity(true, ElevationCalibration::automatic, 200);
  EXPECT_GE(last.elevation.pairs, 10U);
  EXPECT_NEAR(last.elevation.estimate_deg, 0.0, 0.03);
}

TEST(ElevationCalibration, OffMeasuresNothing) {
  const auto last = runCity(false, ElevationCalibration::off, 40);
  EXPECT_EQ(last.elevation.pairs, 0U);
  EXPECT_EQ(last.elevation.applied_deg, 0.0);
}

TEST(ElevationCalibration, ModeIsParsedStrictly) {
  const auto parse = [](const std::string& text) {
    return swicp::odometry::parseConfig(swicp::IniDocument::parse(text, "calib.ini"));
  };
  EXPECT_EQ(parse("[odometry]\nelevation_calibration = auto\n").odometry.elevation_calibration,
            ElevationCalibration::automatic);
  EXPECT_EQ(parse("[odometry]\nelevation_calibration = on\n").odometry.elevation_calibration, ElevationCalibration::on);
  try {
    parse("[odometry]\nelevation_calibration = sometimes\n");
    FAIL() << "no error";
  } catch (const swicp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("calib.ini:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("off, on or auto"), std::string::npos) << e.what();
  }
}

}  // namespace
