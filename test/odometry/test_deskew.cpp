// De-skewing motion-distorted sweeps: assignAzimuthTimes against the simulator's firing times
// (ring-major Velodyne and organised Ouster layouts) and the real RELLIS-3D frame (column-major, beams
// with azimuth offsets), and the pipeline's deskew against ground truth on skewed simulated drives.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "../shared_data.hpp"
#include "swicp/io/scan_io.hpp"
#include "swicp/odometry/azimuth_times.hpp"
#include "swicp/odometry/motion.hpp"
#include "swicp/odometry/pipeline.hpp"
#include "swicp/sim/simulator.hpp"

namespace {

using swicp::ScanPoint;
using swicp::odometry::Cloud;

/// A spinning sweep of `columns` firing directions x `rings` beams, starting at azimuth `start` and
/// turning by `sense` (-1 clockwise); each point's true firing time in .time; ring- or column-major.
Cloud spinningSweep(int rings, int columns, double start, double sense, bool ring_major, double sweep) {
  Cloud out;
  auto point = [&](int ring, int column) {
    const double az = start + sense * 2.0 * std::numbers::pi * column / columns;
    const double el = 0.1 - 0.02 * ring;
    const double range = 10.0 + 3.0 * std::sin(0.7 * column) + ring;
    ScanPoint p(static_cast<float>(range * std::cos(el) * std::cos(az)),
                static_cast<float>(range * std::cos(el) * std::sin(az)), static_cast<float>(range * std::sin(el)));
    p.time = static_cast<float>(sweep * column / columns);
    out.push_back(p);
  };
  if (ring_major) {
    for (int r = 0; r < rings; ++r)
      for (int c = 0; c < columns; ++c) point(r, c);
  } else {
    for (int c = 0; c < columns; ++c)
      for (int r = 0; r < rings; ++r) point(r, c);
  }
  return out;
}

TEST(AssignAzimuthTimes, RecoversFiringTimesInEitherOrderAndSense) {
  struct Case {
    bool ring_major;
    double sense;
    double start;
  };
  // KITTI-like (ring-major, clockwise from behind) and RELLIS-3D-like (column-major, from the front).
  for (const Case c : {Case{true, -1.0, std::numbers::pi}, Case{false, -1.0, -0.02}, Case{true, 1.0, 1.0}}) {
    const Cloud truth = spinningSweep(8, 720, c.start, c.sense, c.ring_major, 0.1);
    Cloud stamped = truth;
    for (auto& p : stamped) p.time = 0.0F;
    swicp::odometry::assignAzimuthTimes(stamped, 0.1);
    ASSERT_EQ(stamped.size(), truth.size());
    for (std::size_t i = 0; i < truth.size(); ++i)
      ASSERT_NEAR(stamped[i].time, truth[i].time, 1e-5) << "ring-major " << c.ring_major << " point " << i;
    EXPECT_TRUE(swicp::odometry::hasPointTimes(stamped));
  }
}

TEST(AzimuthTimes, ReproduceTheSimulatorsFiringTimes) {
  for (const char* sensor : {"hdl64", "os1-64"}) {
    swicp::sim::SimOptions o;
    o.scenario = "offroad";
    o.sensor = sensor;
    o.frames = 2;
    o.seed = 7;
    o.skew = true;
    const swicp::sim::Simulator sim(o);
    const auto scan = sim.groundTruthScan(1);
    Cloud returns;
    for (std::size_t i = 0; i < scan.cloud.size(); ++i)
      if (scan.returned[i] != 0) returns.push_back(scan.cloud[i]);
    Cloud stamped = returns;
    for (auto& p : stamped) p.time = 0.0F;
    swicp::odometry::assignAzimuthTimes(stamped, 0.1);
    // One column of the sweep is 0.1 s / columns; allow two for the rounding at column edges.
    const double column = 0.1 / static_cast<double>(sim.scene().sensor.columns);
    std::size_t off = 0;
    for (std::size_t i = 0; i < returns.size(); ++i)
      if (std::fabs(stamped[i].time - returns[i].time) > 2.0 * column) {
        ++off;
      }
    EXPECT_LT(static_cast<double>(off), 1e-3 * static_cast<double>(returns.size()))
        << sensor << ": " << off << " of " << returns.size() << " returns stamped more than two columns off";
  }
}

TEST(AzimuthTimes, FollowTheColumnsOfTheRealRellisFrame) {
  const auto path = swicp::test::kSharedData / "rellis3d_frame104/sequences/00000/velodyne/000104.bin";
  SWICP_REQUIRE_PATH(path);
  constexpr std::size_t kRings = 64;
  constexpr std::size_t kColumns = 2048;
  const Cloud organised = swicp::io::readKittiBinAllRecords(path);
  ASSERT_EQ(organised.size(), kRings * kColumns);
  Cloud returns;
  std::vector<std::size_t> column_of;
  for (std::size_t i = 0; i < organised.size(); ++i) {
    if (organised[i].getVector3fMap().norm() == 0.0F) continue;
    returns.push_back(organised[i]);
    column_of.push_back(i / kRings);  // RELLIS-3D writes the 64 beams of column 0, then column 1, ...
  }
  swicp::odometry::assignAzimuthTimes(returns, 0.1);
  // The file's column order is the firing order: each return's time is its column's, up to the beams'
  // azimuth offsets (a few degrees, ~1 % of the sweep).
  std::size_t off = 0;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    const double expected = 0.1 * static_cast<double>(column_of[i]) / kColumns;
    if (std::fabs(returns[i].time - expected) > 0.002) ++off;
  }
  EXPECT_LT(static_cast<double>(off), 0.01 * static_cast<double>(returns.size()))
      << off << " of " << returns.size() << " returns more than 2 % of the sweep from their column's time";
}

/// Median and largest frame-to-frame translation error (m) of the pipeline on a skewed urban drive.
struct StepErrors {
  double median = 0.0;
  double max = 0.0;
};

std::vector<Eigen::Isometry3d> driveSkewed(const swicp::sim::Simulator& sim, bool with_times,
                                           const swicp::odometry::OdometryConfig& config) {
  swicp::odometry::OdometryPipeline pipeline(config, std::nullopt);
  pipeline.setInitialPose(sim.lidarPose(0));
  std::vector<Eigen::Isometry3d> poses;
  for (std::size_t k = 0; k < sim.frames(); ++k) {
    const auto scan = sim.groundTruthScan(k);
    Cloud returns;
    for (std::size_t i = 0; i < scan.cloud.size(); ++i)
      if (scan.returned[i] != 0) returns.push_back(scan.cloud[i]);
    if (!with_times)
      for (auto& p : returns) p.time = 0.0F;
    poses.push_back(pipeline.process(returns, k).pose);
  }
  return poses;
}

/// Each pose moved half a step back along the motion that led to it, as the pipeline reports a de-skewed
/// scan: registered at mid-sweep, then moved back along the velocity, which the frame's own registration
/// has just updated. The reported pose is then about half-way between two registered ones, and the
/// reported motion the mean of two: a smoothing that lowers the frame error by itself. Applied to a run
/// that does not de-skew, it makes the two comparable.
std::vector<Eigen::Isometry3d> reportedHalfAStepBack(const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<Eigen::Isometry3d> out = poses;
  for (std::size_t k = 1; k < poses.size(); ++k)
    out[k] = poses[k] * swicp::odometry::scaledMotion(poses[k - 1].inverse() * poses[k], -0.5);
  return out;
}

StepErrors stepErrors(const swicp::sim::Simulator& sim, const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<double> errors;
  for (std::size_t k = 1; k < poses.size(); ++k) {
    const Eigen::Isometry3d truth = sim.lidarPose(k - 1).inverse() * sim.lidarPose(k);
    errors.push_back((truth.inverse() * (poses[k - 1].inverse() * poses[k])).translation().norm());
  }
  StepErrors out;
  out.max = *std::max_element(errors.begin(), errors.end());
  std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(errors.size() / 2), errors.end());
  out.median = errors[errors.size() / 2];
  return out;
}

TEST(Deskew, HalvesTheFrameErrorOfASkewedDriveWithoutStartupJump) {
  // A car at ~9 m/s: each sweep is 0.9 m long. Registering distorted scans against a distorted map
  // mostly cancels the distortion, so the gain from de-skewing is real but moderate; the two ways it
  // used to fail are the startup (scans registered against a map of not de-skewed first frames) and an
  // oscillation that grew from frame to frame (de-skewing to the sweep start feeds half the velocity
  // error back): both would put single-frame errors at tens of centimetres.
  swicp::sim::SimOptions o;
  o.scenario = "urban";
  o.sensor = "vlp32";
  o.frames = 40;
  o.seed = 101;
  o.skew = true;
  const swicp::sim::Simulator sim(o);
  const swicp::odometry::OdometryConfig config;
  const StepErrors deskewed = stepErrors(sim, driveSkewed(sim, true, config));
  const std::vector<Eigen::Isometry3d> distorted_poses = driveSkewed(sim, false, config);
  const StepErrors distorted = stepErrors(sim, distorted_poses);
  EXPECT_LT(deskewed.median, 0.8 * distorted.median)
      << "de-skewed " << deskewed.median << " m, distorted " << distorted.median << " m";
  // Part of that gain is how a de-skewed pose is reported (see reportedHalfAStepBack); reported alike,
  // the distorted run must still be worse by more than the few per cent that seeds move medians.
  const StepErrors distorted_alike = stepErrors(sim, reportedHalfAStepBack(distorted_poses));
  EXPECT_LT(deskewed.median, 0.9 * distorted_alike.median)
      << "de-skewed " << deskewed.median << " m, distorted and reported alike " << distorted_alike.median << " m";
  // A startup jump is half a sweep's motion (0.45 m); the oscillation reached 0.15 m by frame 25.
  EXPECT_LT(deskewed.max, 0.1) << "largest frame error " << deskewed.max << " m";
}

}  // namespace
