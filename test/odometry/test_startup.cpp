// The startup search on a simulated highway, where the first step must be found without a velocity.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>
#include <unistd.h>

#include "swicp/io/poses.hpp"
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

}  // namespace
