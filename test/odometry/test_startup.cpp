// The startup search on a simulated highway, where the first step must be found without a velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>
#include <unistd.h>

#include "swicp/core/ini.hpp"
#include "swicp/core/label_map.hpp"
#include "swicp/io/poses.hpp"
#include "swicp/odometry/pipeline.hpp"
#include "swicp/odometry/runner.hpp"
#include "swicp/sim/simulator.hpp"

namespace {

namespace fs = std::filesystem;

/// A two-frame simulated highway drive at 25 m/s, written as swicp_simulate writes it.
fs::path writeHighway(std::uint64_t seed) {
  const fs::path dir =
      fs::temp_directory_path() / ("swicp_startup_test_" + std::to_string(::getpid()) + "_" + std::to_string(seed));
  swicp::sim::SimOptions o;
  o.scenario = "highway";
  o.frames = 2;
  o.seed = seed;
  (void)swicp::sim::simulateSequence(o, dir);
  return dir;
}

/// Error (m) of the first step swicp_odometry's defaults register on `sequence`.
double firstStepError(const fs::path& sequence, const std::vector<std::string>& overrides = {}) {
  swicp::odometry::RunOptions options;
  options.sequence = sequence;
  options.overrides = overrides;
  const swicp::odometry::RunSummary run = swicp::odometry::runSequence(options);
  const swicp::io::Trajectory reference = swicp::io::readKittiPoses(sequence / "poses.txt");
  const Eigen::Isometry3d step = run.poses[0].inverse() * run.poses[1];
  const Eigen::Isometry3d true_step = reference[0].inverse() * reference[1];
  return (true_step.inverse() * step).translation().norm();
}

// Seed 502's guard-rail posts stand 2 m apart: from standing still ICP settles 2 m short of the 2.5 m
// step, and that alias leaves fewer scan points far from the map (the faster sensor sees more of what the
// first scan's blind circle and occluders hid), so the point-to-point misfit alone preferred it. Its
// point-to-plane rms is 1.6x the truth's; the startup search now lets that decide between fits alike.
TEST(StartupSearch, TakesTheTrueStepOverAGuardRailAliasTwoMetresShort) {
  const fs::path sequence = writeHighway(502);
  EXPECT_GT(firstStepError(sequence, {"odometry.startup_max_speed=0"}), 1.5)
      << "control: the standing start alone lands on the alias";
  EXPECT_LT(firstStepError(sequence), 0.1);
  fs::remove_all(sequence);
}

/// Error (m) of the first step the defaults register on a simulated car whose LiDAR is turned by `yaw`
/// degrees about its vertical axis: every scan is seen in the turned frame, and so is the true step.
double firstStepErrorTurned(const swicp::sim::Simulator& sim, double yaw_deg, double period) {
  const Eigen::Isometry3d turn(Eigen::AngleAxisd(yaw_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ()));
  const auto turned = [&](std::size_t k) {
    swicp::odometry::Cloud scan = sim.groundTruthScan(k).cloud;
    for (auto& p : scan) p.getVector3fMap() = turn.cast<float>() * p.getVector3fMap();
    return scan;
  };
  const swicp::IniDocument doc = swicp::IniDocument::load(swicp::odometry::defaultConfigFor("semantickitti"));
  swicp::odometry::OdometryPipeline pipeline(
      swicp::odometry::parseConfig(doc),
      swicp::WeightPipeline::fromConfig(doc, swicp::LabelMap::builtin("semantickitti"), {}));
  pipeline.setFramePeriod(period);
  (void)pipeline.process(turned(0), 0);
  const Eigen::Isometry3d step = pipeline.process(turned(1), 1).pose;
  const Eigen::Isometry3d true_step = turn * sim.lidarPose(0).inverse() * sim.lidarPose(1) * turn.inverse();
  std::cout << "yaw " << yaw_deg << ": step " << true_step.translation().transpose() << ", error "
            << (true_step.inverse() * step).translation().norm() << " m\n";
  return (true_step.inverse() * step).translation().norm();
}

TEST(StartupSearch, FindsAFastFirstStepWhicheverWayTheSensorFaces) {
  swicp::sim::SimOptions o;
  o.scenario = "highway";
  o.frames = 2;
  o.seed = 503;
  o.rate = 2.0;
  const swicp::sim::Simulator sim(o);
  for (const double yaw : {0.0, 90.0, -90.0, 180.0}) EXPECT_LT(firstStepErrorTurned(sim, yaw, 0.5), 0.1) << yaw;
}

}  // namespace
